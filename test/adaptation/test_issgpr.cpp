// I-SSGPR (adaptation/issgpr.h): the incremental Cholesky updates give the batch Bayesian linear
// regression solution, many features approach the exact GP of eq. 6.2, and it learns Sarcos.
#include <gtest/gtest.h>

#include <cmath>

#include "adaptation/exact_gp.h"
#include "adaptation/issgpr.h"
#include "adaptation/regression_eval.h"
#include "adaptation/split_mix64.h"
#include "sarcos_fixture.h"

namespace ebba::adaptation {
namespace {

GpHyperparameters hyper1d() {
  GpHyperparameters h;
  h.signal_std = 1.0;
  h.noise_std = 0.05;
  h.lengthscales = Eigen::VectorXd::Constant(1, 0.15);
  return h;
}

struct Samples {
  Eigen::MatrixXd x;  // N x 1
  Eigen::MatrixXd y;  // N x 2
};

Samples sine(int n, std::uint64_t seed) {
  SplitMix64 rng(seed);
  Samples s{Eigen::MatrixXd(n, 1), Eigen::MatrixXd(n, 2)};
  for (int i = 0; i < n; ++i) {
    const double x = rng.uniform();
    s.x(i, 0) = x;
    s.y(i, 0) = std::sin(6.0 * x) + 0.05 * rng.normal();
    s.y(i, 1) = std::cos(4.0 * x) + 0.05 * rng.normal();
  }
  return s;
}

TEST(Issgpr, IncrementalUpdatesEqualTheBatchSolution) {
  const Samples s = sine(300, 3);
  IncrementalSsgpr m(1, 2, 40, hyper1d(), 11);
  const Eigen::Vector2d mean(0.1, -0.2);
  m.setPriorMean(mean);
  for (int i = 0; i < 300; ++i) m.learn(s.x.row(i).transpose(), s.y.row(i).transpose());
  // Batch Bayesian linear regression on the same basis: A = Phi^T Phi + sigma_n^2 I.
  Eigen::MatrixXd phi(300, 80);
  for (int i = 0; i < 300; ++i) phi.row(i) = m.basis(s.x.row(i).transpose()).transpose();
  const Eigen::MatrixXd A =
      phi.transpose() * phi + m.noiseVariance() * Eigen::MatrixXd::Identity(80, 80);
  const Eigen::MatrixXd w = A.ldlt().solve(phi.transpose() * (s.y.rowwise() - mean.transpose()));
  Eigen::VectorXd mu(2);
  double var = 0.0;
  for (double x = 0.0; x <= 1.0; x += 0.05) {
    const Eigen::VectorXd f = m.basis(Eigen::VectorXd::Constant(1, x));
    m.predict(Eigen::VectorXd::Constant(1, x), mu, &var);
    const Eigen::VectorXd batch = w.transpose() * f + mean;
    EXPECT_NEAR(mu(0), batch(0), 1e-7);
    EXPECT_NEAR(mu(1), batch(1), 1e-7);
    EXPECT_NEAR(var, m.noiseVariance() * (1.0 + f.dot(A.ldlt().solve(f))), 1e-9);
  }
  EXPECT_EQ(m.samples(), 300);
}

TEST(Issgpr, ManyFeaturesApproachTheExactGp) {
  const Samples s = sine(200, 5);
  ExactGp gp(hyper1d());
  gp.fit(s.x, s.y);
  IncrementalSsgpr m(1, 2, 1000, hyper1d(), 7);
  IncrementalSsgpr few(1, 2, 5, hyper1d(), 7);
  for (int i = 0; i < 200; ++i) {
    m.learn(s.x.row(i).transpose(), s.y.row(i).transpose());
    few.learn(s.x.row(i).transpose(), s.y.row(i).transpose());
  }
  Eigen::MatrixXd grid(21, 1), exact(21, 2);
  for (int i = 0; i <= 20; ++i) grid(i, 0) = 0.05 * i;
  gp.predict(grid, exact, nullptr);
  double errMany = 0.0, errFew = 0.0;
  Eigen::VectorXd mu(2);
  for (int i = 0; i <= 20; ++i) {
    m.predict(grid.row(i).transpose(), mu);
    errMany = std::max(errMany, (mu - exact.row(i).transpose()).cwiseAbs().maxCoeff());
    few.predict(grid.row(i).transpose(), mu);
    errFew = std::max(errFew, (mu - exact.row(i).transpose()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(errMany, 0.05);
  EXPECT_GT(errFew, errMany);  // 5 features cannot represent two sines
}

TEST(Issgpr, VarianceGrowsAwayFromTheData) {
  IncrementalSsgpr m(1, 1, 200, hyper1d(), 1);
  SplitMix64 rng(2);
  for (int i = 0; i < 100; ++i) {
    const double x = 0.5 * rng.uniform();  // data on [0, 0.5] only
    m.learn(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, std::sin(6 * x)));
  }
  Eigen::VectorXd mu(1);
  double near = 0.0, far = 0.0;
  m.predict(Eigen::VectorXd::Constant(1, 0.25), mu, &near);
  m.predict(Eigen::VectorXd::Constant(1, 2.0), mu, &far);
  EXPECT_GT(far, 5.0 * near);
  EXPECT_NEAR(mu(0), 0.0, 0.3);  // back to the prior mean far from the data
}

TEST(Issgpr, RefusesBadSizes) {
  EXPECT_THROW(IncrementalSsgpr(0, 1, 10, hyper1d(), 1), std::invalid_argument);
  EXPECT_THROW(IncrementalSsgpr(1, 1, 0, hyper1d(), 1), std::invalid_argument);
  GpHyperparameters ard = hyper1d();
  ard.lengthscales = Eigen::VectorXd::Constant(3, 0.2);
  EXPECT_THROW(IncrementalSsgpr(2, 1, 10, ard, 1), std::invalid_argument);
  IncrementalSsgpr m(2, 1, 10, hyper1d(), 1);
  EXPECT_THROW(m.learn(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(1)), std::invalid_argument);
  m.learn(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(1));
  EXPECT_THROW(m.setPriorMean(Eigen::VectorXd::Zero(1)), std::logic_error);
}

// Fold 0 of Sarcos with the hyperparameters the exact GP's ML fit gives there: I-SSGPR with
// 200 features explains most of the variance, 20 features less.
TEST(Issgpr, LearnsSarcosFold0) {
  const Eigen::MatrixXd m = CsvMatrix::load(testing::sarcosPath(), 28);
  RegressOptions o;
  o.model = RegressModel::Issgpr;
  o.only_fold = 0;
  o.hyper.signal_std = 0.3;
  o.hyper.noise_std = 0.02;
  o.hyper.lengthscales = Eigen::VectorXd::Constant(1, 1.0);
  const RegressReport r200 = RegressionEval::crossValidate(m, 21, o);
  o.issgpr_features = 20;
  const RegressReport r20 = RegressionEval::crossValidate(m, 21, o);
  EXPECT_EQ(r200.folds[0].model_size, 400);
  EXPECT_LT(r200.nmse, 0.15);
  EXPECT_LT(r200.mse01, r20.mse01);
}

}  // namespace
}  // namespace ebba::adaptation
