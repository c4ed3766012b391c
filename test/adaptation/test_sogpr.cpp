// SOGPR (thesis 6.2): exactness of the incremental inverse, learning rules, duplicates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "adaptation/exact_gp.h"
#include "adaptation/sogpr.h"
#include "adaptation/split_mix64.h"
#include "sarcos_fixture.h"

namespace ebba::adaptation {
namespace {

GpHyperparameters hyper(double sf, double sn, double l) {
  GpHyperparameters h;
  h.signal_std = sf;
  h.noise_std = sn;
  h.lengthscales = Eigen::VectorXd::Constant(1, l);
  return h;
}

Eigen::Vector2d target(const Eigen::Vector3d& x) {
  return Eigen::Vector2d(std::sin(4 * x(0)) + x(1) * x(2), std::cos(3 * x(1)) - x(0));
}

struct MixedCase {
  ReplacementType replacement;
  ImportanceType importance;
  double noise_std;
  bool sherman_morrison = false;
};

class SogprMixed : public ::testing::TestWithParam<MixedCase> {};

// 10,000 mixed updates (augment, replacement, sample learning) on a stream whose input density
// drifts, so that every update kind keeps happening; then K^-1 must equal a direct inverse.
TEST_P(SogprMixed, InverseMatchesDirectInverseAfter10000MixedUpdates) {
  const MixedCase c = GetParam();
  SogprOptions o;
  o.budget = 60;
  o.replacement = c.replacement;
  o.importance = c.importance;
  o.sherman_morrison = c.sherman_morrison;
  o.delta_min = c.importance == ImportanceType::Distance ? 0.12 : 0.05;
  o.alpha_mem = 0.8;
  Sogpr m(3, 2, o, hyper(1.0, c.noise_std, 0.3));
  SplitMix64 rng(7);
  for (int i = 0; i < 10000; ++i) {
    const double shift = 0.5 * std::sin(i * 1e-3);
    Eigen::Vector3d x;
    for (int d = 0; d < 3; ++d) x(d) = shift + rng.uniform();
    Eigen::Vector2d y = target(x);
    y(0) += 0.05 * rng.normal();
    m.learn(x, y);
  }
  const SogprStats& s = m.stats();
  EXPECT_EQ(m.size(), 60);
  EXPECT_GT(s.sample_learning, 1000);
  EXPECT_GT(s.replaced, 500);
  EXPECT_EQ(s.augmented, 60);
  EXPECT_LT(testing::relativeInverseError(m), 1e-8);
  EXPECT_LT(m.inverseResidual(), 1e-8);
  // alpha = K^-1 Y is kept too: predictions equal an exact GP on the kernel elements.
  ExactGp gp(m.hyperparameters());
  gp.fit(m.inputs().transpose(), m.outputs(), false);
  Eigen::MatrixXd q = Eigen::MatrixXd::Random(20, 3).array() * 0.5 + 0.5;
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  gp.predict(q, mean, &var);
  Eigen::VectorXd mu(2), v(2);
  for (int i = 0; i < q.rows(); ++i) {
    m.predict(q.row(i).transpose(), mu, v);
    EXPECT_NEAR(mu(0), mean(i, 0), 1e-8);
    EXPECT_NEAR(mu(1), mean(i, 1), 1e-8);
    EXPECT_NEAR(v(0), var(i), 1e-8);
    EXPECT_EQ(v(0), v(1));
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllModes, SogprMixed,
    ::testing::Values(MixedCase{ReplacementType::SlidingWindow, ImportanceType::Distance, 0.05},
                      MixedCase{ReplacementType::Importance, ImportanceType::Distance, 0.05},
                      MixedCase{ReplacementType::Importance, ImportanceType::Variance, 0.05},
                      MixedCase{ReplacementType::SlidingWindow, ImportanceType::Variance, 0.05},
                      MixedCase{ReplacementType::SlidingWindow, ImportanceType::Distance, 0.003},
                      MixedCase{ReplacementType::Importance, ImportanceType::Distance, 0.003},
                      MixedCase{ReplacementType::Importance, ImportanceType::Distance, 0.05, true},
                      MixedCase{ReplacementType::Importance, ImportanceType::Variance, 0.003,
                                true}));

// Without the residual test the incremental inverse is left alone; a forced schedule alone must
// also keep it exact.
TEST(Sogpr, ScheduledRefactorizationKeepsInverseExact) {
  SogprOptions o;
  o.budget = 40;
  o.delta_min = 0.1;
  o.check_interval = 0;
  o.refactor_interval = 100;
  Sogpr m(3, 2, o, hyper(1.0, 0.01, 0.3));
  SplitMix64 rng(3);
  for (int i = 0; i < 5000; ++i) {
    Eigen::Vector3d x(rng.uniform(), rng.uniform(), rng.uniform());
    m.learn(x, target(x));
  }
  EXPECT_GT(m.stats().refactorizations, 5);
  EXPECT_LT(testing::relativeInverseError(m), 1e-8);
}

TEST(Sogpr, SampleLearningAveragesOutputsOfNearestElement) {  // eq. 6.7, 6.8
  SogprOptions o;
  o.delta_min = 0.5;
  o.alpha_mem = 0.9;
  Sogpr m(2, 1, o, hyper(1.0, 0.1, 1.0));
  m.learn(Eigen::Vector2d(0, 0), Eigen::VectorXd::Constant(1, 1.0));
  m.learn(Eigen::Vector2d(3, 3), Eigen::VectorXd::Constant(1, 5.0));
  EXPECT_EQ(m.learn(Eigen::Vector2d(0.1, 0), Eigen::VectorXd::Constant(1, 3.0)),
            LearnResult::SampleLearning);
  ASSERT_EQ(m.size(), 2);
  EXPECT_NEAR(m.outputs()(0, 0), 0.9 * 1.0 + 0.1 * 3.0, 1e-12);
  EXPECT_NEAR(m.outputs()(1, 0), 5.0, 1e-12);
  // alpha stays consistent with the changed output.
  ExactGp gp(m.hyperparameters());
  gp.fit(m.inputs().transpose(), m.outputs(), false);
  Eigen::MatrixXd mean;
  gp.predict(Eigen::RowVector2d(0.5, 0.5), mean);
  Eigen::VectorXd mu(1), v(1);
  m.predict(Eigen::Vector2d(0.5, 0.5), mu, v);
  EXPECT_NEAR(mu(0), mean(0, 0), 1e-12);
}

TEST(Sogpr, SlidingWindowForgetsTheOldestElement) {  // eq. 6.11-6.13
  SogprOptions o;
  o.budget = 3;
  o.delta_min = 0.5;
  Sogpr m(1, 1, o, hyper(1.0, 0.1, 1.0));
  for (double x : {0.0, 1.0, 2.0, 3.0})
    m.learn(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, x));
  ASSERT_EQ(m.size(), 3);
  const Eigen::MatrixXd in = m.inputs();
  EXPECT_EQ((in.array() == 0.0).count(), 0);  // 0 was the oldest
  EXPECT_EQ((in.array() == 3.0).count(), 1);
  EXPECT_LT(testing::relativeInverseError(m), 1e-12);
}

TEST(Sogpr, ImportanceReplacementDropsTheMostRedundantElement) {  // eq. 6.14-6.18
  SogprOptions o;
  o.budget = 3;
  o.delta_min = 0.05;
  o.replacement = ReplacementType::Importance;
  Sogpr m(1, 1, o, hyper(1.0, 0.1, 1.0));
  for (double x : {0.0, 0.1, 5.0, 9.0})
    m.learn(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, x));
  const Eigen::MatrixXd in = m.inputs();
  // 0 and 0.1 are the closest pair; one of them went, 5 and 9 stay.
  EXPECT_EQ((in.array() == 5.0).count(), 1);
  EXPECT_EQ((in.array() == 9.0).count(), 1);
  EXPECT_EQ((in.array() <= 0.1).count(), 1);
  EXPECT_LT(testing::relativeInverseError(m), 1e-12);
  const Eigen::VectorXd imp = m.importanceList();
  EXPECT_NEAR(imp.minCoeff(), 4.0, 1e-12);  // distances now: 4 or 4.9/5 (nearest neighbours)
}

TEST(Sogpr, AdaptedThresholdIsTheLeastImportanceOnceFull) {  // eq. 6.19
  SogprOptions o;
  o.budget = 4;
  o.delta_min = 0.05;
  o.adapt_delta = true;
  Sogpr m(1, 1, o, hyper(1.0, 0.1, 1.0));
  for (double x : {0.0, 1.0, 3.0})
    m.learn(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, 0.0));
  EXPECT_EQ(m.deltaMin(), 0.05);  // n < M: unchanged
  m.learn(Eigen::VectorXd::Constant(1, 7.0), Eigen::VectorXd::Constant(1, 0.0));
  EXPECT_NEAR(m.deltaMin(), 1.0, 1e-12);
}

class SogprDuplicates : public ::testing::TestWithParam<ImportanceType> {};

// Identical inputs with different outputs: forced into the kernel matrix (delta_min < 0) the
// noise term keeps K invertible, and removing one of several identical elements (an
// ill-conditioned update) is caught by the residual test; the prediction there is the average.
TEST_P(SogprDuplicates, IdenticalInputsWithDifferentOutputsStayExact) {
  for (ReplacementType rt : {ReplacementType::SlidingWindow, ReplacementType::Importance}) {
    SogprOptions o;
    o.budget = 30;
    o.delta_min = -1.0;  // every sample is case-learned, duplicates included
    o.importance = GetParam();
    o.replacement = rt;
    Sogpr m(2, 1, o, hyper(1.0, 0.05, 0.5));
    const Eigen::Vector2d x(0.3, 0.7);
    double worst = 0;
    for (int i = 0; i < 200; ++i) {
      m.learn(x, Eigen::VectorXd::Constant(1, i % 2 ? 1.0 : 0.0));
      m.learn(Eigen::Vector2d(0.05 * (i % 7), 0.1 * (i % 5)), Eigen::VectorXd::Constant(1, 0.5));
      worst = std::max(worst, testing::relativeInverseError(m));
    }
    EXPECT_EQ(m.size(), 30);
    EXPECT_LT(worst, 1e-8);  // after every single update
    Eigen::VectorXd mu(1), v(1);
    m.predict(x, mu, v);
    EXPECT_TRUE(std::isfinite(mu(0)));
    EXPECT_GE(v(0), 0.0);
    // The sliding window holds the last 15 copies of x: 8 with output 1, 7 with output 0 (plus
    // grid points with 0.5 nearby).
    if (rt == ReplacementType::SlidingWindow) {
      EXPECT_NEAR(mu(0), 0.5, 0.1);
    }
  }
  // Duplicates arriving normally are sample-learned (distance 0 <= delta_min).
  SogprOptions o2;
  const Eigen::Vector2d x(0.3, 0.7);
  Sogpr m2(2, 1, o2, hyper(1.0, 0.05, 0.5));
  m2.learn(x, Eigen::VectorXd::Constant(1, 0.0));
  EXPECT_EQ(m2.learn(x, Eigen::VectorXd::Constant(1, 1.0)), LearnResult::SampleLearning);
  EXPECT_NEAR(m2.outputs()(0, 0), 0.1, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(BothMetrics, SogprDuplicates,
                         ::testing::Values(ImportanceType::Distance, ImportanceType::Variance));

TEST(Sogpr, PredictionBeforeLearningIsThePrior) {
  Sogpr m(2, 3, SogprOptions(), hyper(0.5, 0.1, 1.0));
  m.setPriorMean(Eigen::Vector3d(1, 2, 3));
  Eigen::VectorXd mu(3), v(3);
  m.predict(Eigen::Vector2d(0, 0), mu, v);
  EXPECT_EQ(mu, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(v(0), 0.25);
}

TEST(Sogpr, RejectsBadInput) {
  EXPECT_THROW(Sogpr(0, 1), std::invalid_argument);
  EXPECT_THROW(Sogpr(2, 1, SogprOptions(), hyper(1, 0, 1)), std::invalid_argument);
  Sogpr m(2, 1);
  EXPECT_THROW(m.learn(Eigen::Vector3d(0, 0, 0), Eigen::VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW(m.learn(Eigen::Vector2d(NAN, 0), Eigen::VectorXd::Zero(1)), std::invalid_argument);
}

}  // namespace
}  // namespace ebba::adaptation

namespace ebba::adaptation {
namespace {

// The hardest stream for the incremental inverse: the Sarcos rows in time order (consecutive
// inputs nearly identical), every one of 10,000 samples forced into the full kernel matrix.
TEST(Sogpr, TimeOrderedSarcosStreamKeepsInverseExact) {
  const Eigen::MatrixXd& d = testing::sarcosScaled();
  for (int mode = 0; mode < 3; ++mode) {
    SogprOptions o;
    o.delta_min = -1;
    o.replacement = mode == 0 ? ReplacementType::SlidingWindow : ReplacementType::Importance;
    o.sherman_morrison = mode == 2;
    Sogpr m(21, 7, o, hyper(0.39, 0.021, 1.45));
    double worst = 0;
    Eigen::VectorXd x(21);
    for (int i = 0; i < 10000; ++i) {
      const int k = i % static_cast<int>(d.rows());
      x = d.row(k).head(21).transpose().array() + 1e-2 * (i / static_cast<int>(d.rows()));
      m.learn(x, d.row(k).tail(7).transpose());
      if (i % 1000 == 999) worst = std::max(worst, testing::relativeInverseError(m));
    }
    EXPECT_EQ(m.stats().replaced, 10000 - 200);
    EXPECT_LT(worst, 1e-8);
  }
}

}  // namespace
}  // namespace ebba::adaptation
