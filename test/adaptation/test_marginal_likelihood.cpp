// Log marginal likelihood (eq. 6.20) and its analytic gradients (eq. 6.22-6.25) against finite
// differences; gradient ascent (eq. 6.21) and the exact GP.
#include <gtest/gtest.h>

#include <cmath>

#include "adaptation/exact_gp.h"
#include "adaptation/marginal_likelihood.h"
#include "adaptation/split_mix64.h"

namespace ebba::adaptation {
namespace {

struct Data {
  Eigen::MatrixXd x;  // D x n
  Eigen::MatrixXd y;  // n x A
};

Data makeData(int n, double noise, std::uint64_t seed) {
  SplitMix64 rng(seed);
  Data d{Eigen::MatrixXd(3, n), Eigen::MatrixXd(n, 2)};
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) d.x(k, i) = rng.uniform();
    d.y(i, 0) = std::sin(3 * d.x(0, i)) + 0.5 * d.x(1, i) + noise * rng.normal();
    d.y(i, 1) = std::cos(2 * d.x(2, i)) + noise * rng.normal();
  }
  return d;
}

void expectGradientMatchesFiniteDifferences(const GpHyperparameters& h) {
  const Data d = makeData(40, 0.1, 11);
  const MarginalLikelihood ml(d.x, d.y);
  const LikelihoodValue v = ml.evaluate(h);
  ASSERT_TRUE(v.ok);
  const Eigen::VectorXd t = h.toLog();
  for (int i = 0; i < t.size(); ++i) {  // d/dlog theta
    const double eps = 1e-5;
    Eigen::VectorXd tp = t, tm = t;
    tp(i) += eps;
    tm(i) -= eps;
    const double fd = (ml.evaluate(GpHyperparameters::fromLog(tp), false).value -
                       ml.evaluate(GpHyperparameters::fromLog(tm), false).value) /
                      (2 * eps);
    EXPECT_NEAR(v.grad_log(i), fd, 1e-6 * std::max(1.0, std::abs(fd))) << "log parameter " << i;
  }
  // d/dtheta exactly as eq. 6.23-6.25.
  const Eigen::VectorXd g = ml.gradient(h);
  const Eigen::VectorXd th = t.array().exp().matrix();
  for (int i = 0; i < th.size(); ++i) {
    const double eps = 1e-6 * th(i);
    Eigen::VectorXd tp = th, tm = th;
    tp(i) += eps;
    tm(i) -= eps;
    const double fd =
        (ml.evaluate(GpHyperparameters::fromLog(tp.array().log().matrix()), false).value -
         ml.evaluate(GpHyperparameters::fromLog(tm.array().log().matrix()), false).value) /
        (2 * eps);
    EXPECT_NEAR(g(i), fd, 1e-5 * std::max(1.0, std::abs(fd))) << "parameter " << i;
  }
}

TEST(MarginalLikelihood, SharedLengthscaleGradientMatchesFiniteDifferences) {
  GpHyperparameters h;
  h.signal_std = 0.8;
  h.noise_std = 0.2;
  h.lengthscales = Eigen::VectorXd::Constant(1, 0.4);
  expectGradientMatchesFiniteDifferences(h);
}

TEST(MarginalLikelihood, ArdGradientMatchesFiniteDifferences) {
  GpHyperparameters h;
  h.signal_std = 1.3;
  h.noise_std = 0.15;
  h.lengthscales = Eigen::Vector3d(0.3, 0.7, 1.5);
  expectGradientMatchesFiniteDifferences(h);
}

TEST(MarginalLikelihood, ValueMatchesDirectFormula) {  // eq. 6.20, two outputs
  const Data d = makeData(15, 0.1, 5);
  GpHyperparameters h;
  const RbfKernel k(h, 3);
  const Eigen::MatrixXd kk = k.matrix(k.scaleColumns(d.x));
  const Eigen::MatrixXd kinv = kk.inverse();
  double expect = 0;
  for (int a = 0; a < 2; ++a)
    expect += -0.5 * d.y.col(a).dot(kinv * d.y.col(a)) - 0.5 * std::log(kk.determinant()) -
              0.5 * 15 * std::log(2 * M_PI);
  EXPECT_NEAR(MarginalLikelihood(d.x, d.y).evaluate(h, false).value, expect, 1e-9);
}

TEST(MarginalLikelihood, GradientAscentRecoversTheNoiseLevel) {
  const Data d = makeData(300, 0.1, 21);
  const MarginalLikelihood ml(d.x, d.y);
  GpHyperparameters start;  // far off: noise 0.5, lengthscale 3
  start.noise_std = 0.5;
  start.lengthscales(0) = 3.0;
  HyperOptOptions o;
  o.max_iterations = 150;
  const HyperOptResult r = ml.maximize(start, o);
  EXPECT_GT(r.log_likelihood, ml.evaluate(start, false).value + 100);
  EXPECT_NEAR(r.hyper.noise_std, 0.1, 0.02);
}

TEST(ExactGp, InterpolatesAndShrinksVarianceAtData) {
  Eigen::MatrixXd x(5, 1), y(5, 1);
  x << 0, 0.25, 0.5, 0.75, 1.0;
  y = (3 * x.array()).sin();
  GpHyperparameters h;
  h.noise_std = 1e-3;
  h.lengthscales(0) = 0.3;
  ExactGp gp(h);
  gp.fit(x, y);
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  gp.predict(x, mean, &var);
  EXPECT_LT((mean - y).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(var.maxCoeff(), 1e-5);
  Eigen::MatrixXd far(1, 1);
  far << 10.0;
  gp.predict(far, mean, &var);
  EXPECT_NEAR(var(0), 1.0, 1e-9);           // prior variance far from the data
  EXPECT_NEAR(mean(0, 0), y.mean(), 1e-9);  // prior mean: output mean
}

}  // namespace
}  // namespace ebba::adaptation
