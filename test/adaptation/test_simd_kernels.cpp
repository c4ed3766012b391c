// The SIMD kernels of a SOGPR prediction against plain references: every kernel, sizes that
// leave tails at every remainder, matrices with an outer stride, and the sizes refused.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "adaptation/simd_kernels.h"
#include "adaptation/sogpr.h"

using namespace ebba::adaptation;

namespace {

std::vector<SimdKernel> kernels() {
  std::vector<SimdKernel> k = {SimdKernel::Portable, SimdKernel::Auto};
  if (cpuHasAvx2Fma()) k.push_back(SimdKernel::Avx2Fma);
  return k;
}

const char* name(SimdKernel k) {
  return k == SimdKernel::Portable ? "portable" : k == SimdKernel::Auto ? "auto" : "avx2fma";
}

// A symmetric matrix (both triangles equal) inside a larger one, so that it has an outer
// stride, and a vector of its size.
struct Problem {
  Eigen::MatrixXd storage;
  Eigen::VectorXd k;
  explicit Problem(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    storage.resize(n + 3, n + 3);
    for (Eigen::Index i = 0; i < storage.size(); ++i) storage.data()[i] = g(rng);
    auto a = storage.topLeftCorner(n, n);
    a = (0.5 * (a + a.transpose())).eval();
    k.resize(n);
    for (int i = 0; i < n; ++i) k(i) = g(rng);
  }
  Eigen::Block<Eigen::MatrixXd> a() { return storage.topLeftCorner(k.size(), k.size()); }
};

// |k|^T |A| |k|: the scale of the rounding errors of k^T A k.
double magnitude(const Eigen::MatrixXd& a, const Eigen::VectorXd& k) {
  return k.cwiseAbs().dot(a.cwiseAbs() * k.cwiseAbs());
}

}  // namespace

TEST(SimdKernels, QuadraticFormMatchesTheMatrixProductAtEverySize) {
  for (int n : {1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 33, 64, 199, 200}) {
    Problem p(n, 100 + n);
    const Eigen::MatrixXd a = p.a();
    const double ref = p.k.dot(a * p.k);
    for (SimdKernel kernel : kernels()) {
      const double q = symmetricQuadForm(p.a(), p.k, kernel);
      EXPECT_NEAR(q, ref, 1e-13 * magnitude(a, p.k)) << name(kernel) << " n " << n;
    }
  }
}

TEST(SimdKernels, QuadraticFormReadsOnlyTheUpperTriangle) {
  Problem p(23, 7);
  const double before = symmetricQuadForm(p.a(), p.k, SimdKernel::Portable);
  // Garbage below the diagonal changes nothing.
  for (int j = 0; j < 23; ++j)
    for (int i = j + 1; i < 23; ++i) p.storage(i, j) = 1e300;
  for (SimdKernel kernel : kernels())
    EXPECT_NEAR(symmetricQuadForm(p.a(), p.k, kernel), before, 1e-12 * std::abs(before))
        << name(kernel);
}

TEST(SimdKernels, BatchedQuadraticFormsEqualOneAtATime) {
  for (int n : {1, 6, 13, 200}) {
    for (int b : {1, 3, 4, 5, 8, 10, 11}) {
      Problem p(n, 7 * n + b);
      std::mt19937 rng(b);
      std::normal_distribution<double> g(0.0, 1.0);
      Eigen::MatrixXd ks(n, b);
      for (Eigen::Index i = 0; i < ks.size(); ++i) ks.data()[i] = g(rng);
      for (SimdKernel kernel : kernels()) {
        Eigen::VectorXd out(b);
        symmetricQuadForms(p.a(), ks, out, kernel);
        const Eigen::MatrixXd a = p.a();
        for (int c = 0; c < b; ++c) {
          const Eigen::VectorXd kc = ks.col(c);
          EXPECT_NEAR(out(c), kc.dot(a * kc), 1e-13 * magnitude(a, kc))
              << name(kernel) << " n " << n << " b " << b << " column " << c;
        }
      }
    }
  }
}

TEST(SimdKernels, RbfValuesMatchStdExpWithinTwoUlp) {
  std::vector<double> x;
  for (double v = 0.0; v >= -750.0; v -= 0.37) x.push_back(v);
  for (double v : {-0.0, -1e-300, -1e-17, -0.34657359027997264, -0.34657359027997270, -1.0, -707.99,
                   -708.0, -708.01, -745.2, -1e6})
    x.push_back(v);
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  Eigen::VectorXd d2(n);
  const double c = -0.5;
  for (Eigen::Index i = 0; i < n; ++i) d2(i) = x[i] / c;
  const double sf2 = 0.73;
  for (SimdKernel kernel : kernels()) {
    Eigen::VectorXd out(n);
    rbfValues(d2, c, sf2, out, kernel);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double ref = sf2 * std::exp(c * d2(i));
      if (c * d2(i) < -708.0) {
        EXPECT_LE(out(i), 1e-307) << name(kernel) << " x " << c * d2(i);
        EXPECT_GE(out(i), 0.0);
      } else {
        EXPECT_NEAR(out(i), ref, 4.5e-16 * ref) << name(kernel) << " x " << c * d2(i);
      }
    }
  }
  // Every tail length of the four lanes.
  for (int m = 1; m <= 9; ++m) {
    Eigen::VectorXd in = Eigen::VectorXd::LinSpaced(m, 0.0, 3.0), a(m), b(m);
    for (SimdKernel kernel : kernels()) {
      rbfValues(in, -0.8, 1.0, a, kernel);
      rbfValues(in, -0.8, 1.0, b, SimdKernel::Portable);
      EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 4.5e-16) << name(kernel) << " m " << m;
    }
  }
}

TEST(SimdKernels, SquaredDistancesAtEveryDimensionAndCount) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int dim = 1; dim <= 13; ++dim) {
    for (int n : {1, 2, 3, 4, 5, 9, 200}) {
      Eigen::MatrixXd storage(dim + 2, n);  // an outer stride
      for (Eigen::Index i = 0; i < storage.size(); ++i) storage.data()[i] = u(rng);
      Eigen::VectorXd x(dim);
      for (int i = 0; i < dim; ++i) x(i) = u(rng);
      const auto xs = storage.topRows(dim);
      const Eigen::VectorXd ref = (xs.colwise() - x).colwise().squaredNorm().transpose();
      for (SimdKernel kernel : kernels()) {
        Eigen::VectorXd out(n);
        squaredDistances(xs, x, out, kernel);
        EXPECT_LE((out - ref).cwiseAbs().maxCoeff(), 1e-14 * (1.0 + ref.maxCoeff()))
            << name(kernel) << " dim " << dim << " n " << n;
      }
    }
  }
}

TEST(SimdKernels, WrongSizesAreRefused) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(3, 3), rect(3, 2);
  Eigen::VectorXd k3 = Eigen::VectorXd::Ones(3), k2 = Eigen::VectorXd::Ones(2), out2(2);
  EXPECT_THROW(symmetricQuadForm(a, k2), std::invalid_argument);
  EXPECT_THROW(symmetricQuadForm(rect, k3), std::invalid_argument);
  Eigen::MatrixXd ks = Eigen::MatrixXd::Ones(3, 4);
  EXPECT_THROW(symmetricQuadForms(a, ks, out2), std::invalid_argument);
  EXPECT_THROW(rbfValues(k3, -1.0, 1.0, out2), std::invalid_argument);
  EXPECT_THROW(squaredDistances(rect, k2, out2), std::invalid_argument);
  if (!cpuHasAvx2Fma()) {
    EXPECT_THROW(symmetricQuadForm(a, k3, SimdKernel::Avx2Fma), std::invalid_argument);
  }
}

// The batched prediction of the model-based configurator equals predict() column by column.
TEST(SimdKernels, SogprBatchPredictionEqualsOneAtATime) {
  SogprOptions o;
  o.budget = 60;
  o.delta_min = 0.05;
  Sogpr gp(5, 3, o);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int s = 0; s < 300; ++s) {
    Eigen::VectorXd x(5), y(3);
    for (int i = 0; i < 5; ++i) x(i) = u(rng);
    y << std::sin(3 * x(0)) + x(1), x(2) * x(3), std::cos(x(4));
    gp.learn(x, y);
  }
  for (int b : {1, 4, 7, 10}) {
    Eigen::MatrixXd xs(5, b), means(3, b);
    Eigen::VectorXd vars(b);
    for (Eigen::Index i = 0; i < xs.size(); ++i) xs.data()[i] = u(rng);
    gp.predictBatch(xs, means, vars);
    for (int c = 0; c < b; ++c) {
      Eigen::VectorXd mean(3), var(3);
      gp.predict(xs.col(c), mean, var);
      EXPECT_LE((means.col(c) - mean).cwiseAbs().maxCoeff(), 1e-12) << "b " << b;
      EXPECT_NEAR(vars(c), var(0), 1e-12) << "b " << b;
    }
  }
  Eigen::MatrixXd wrong(4, 2), means(3, 2);
  Eigen::VectorXd vars(2);
  EXPECT_THROW(gp.predictBatch(wrong, means, vars), std::invalid_argument);
}
