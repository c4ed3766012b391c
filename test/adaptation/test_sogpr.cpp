// SOGPR (thesis 6.2): exactness of the incremental inverse, learning rules, duplicates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <vector>

#include "adaptation/exact_gp.h"
#include "adaptation/sogpr.h"
#include "adaptation/split_mix64.h"
#include "core/input_error.h"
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

// 10,000 samples of target() (the first output noisy) in a unit cube whose corner drifts by
// +-0.5, so that augmentation, replacement and sample learning all keep happening; every model
// learns the same stream.
void learnDriftingStream(std::uint64_t seed, std::initializer_list<Sogpr*> models) {
  SplitMix64 rng(seed);
  for (int i = 0; i < 10000; ++i) {
    const double shift = 0.5 * std::sin(i * 1e-3);
    Eigen::Vector3d x;
    for (int d = 0; d < 3; ++d) x(d) = shift + rng.uniform();
    Eigen::Vector2d y = target(x);
    y(0) += 0.05 * rng.normal();
    for (Sogpr* m : models) m->learn(x, y);
  }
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
  learnDriftingStream(7, {&m});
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

// The sparse posterior (SogprPosterior::Sparse) after new hyperparameters rests on the elements
// alone; every later sample that sample learning absorbs must then make it exactly the batch
// DTC / subset-of-regressors posterior on those elements:
//   mu(x) = prior + k_*^T (sigma_n^2 K + P)^-1 B,  P = sum k_n k_n^T,  B = sum k_n (y_n - prior)^T
// over the elements (with their stored targets) and the absorbed samples. 300 absorbed samples
// with a refresh interval of 64 run both the rank-one updates and the refactorizations.
TEST(SogprSparse, SampleLearningAfterAResetIsTheBatchPosterior) {
  SogprOptions o;
  o.budget = 25;
  o.delta_min = 0.2;
  o.replacement = ReplacementType::Importance;
  o.posterior = SogprPosterior::Sparse;
  o.sparse_refresh_interval = 64;
  const GpHyperparameters h = hyper(0.8, 0.05, 0.4);
  Sogpr m(3, 2, o, h);
  const Eigen::Vector2d prior(0.1, -0.2);
  m.setPriorMean(prior);
  SplitMix64 rng(7);
  auto uniform = [&] { return rng.uniform(); };
  for (int i = 0; i < 120; ++i) {  // fills the budget and replaces
    const Eigen::Vector3d x(uniform(), uniform(), uniform());
    m.learn(x, target(x));
  }
  ASSERT_EQ(m.size(), 25);
  ASSERT_GT(m.stats().replaced, 0);
  m.setHyperparameters(h);  // the sums restart from the elements
  const Eigen::MatrixXd xe = m.inputs();
  const RbfKernel kern(h, 3);
  const Eigen::MatrixXd k0 =
      kern.matrix(kern.scaleColumns(xe)) - kern.noiseVariance() * Eigen::MatrixXd::Identity(25, 25);
  Eigen::MatrixXd p = k0 * k0;
  Eigen::MatrixXd b = k0 * (m.outputs().rowwise() - prior.transpose());
  auto kvec = [&](const Eigen::Vector3d& x) {
    Eigen::VectorXd k(25);
    for (int i = 0; i < 25; ++i)
      k(i) = 0.64 * std::exp(-0.5 * (xe.col(i) - x).squaredNorm() / (0.4 * 0.4));
    return k;
  };
  const long long absorbed_before = m.stats().sample_learning;
  for (int i = 0; i < 300; ++i) {  // within delta_min of an element: sample learning only
    Eigen::Vector3d x = xe.col(i % 25);
    x += 0.05 * Eigen::Vector3d(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5);
    const Eigen::Vector2d y = target(x) + Eigen::Vector2d(0.01 * (uniform() - 0.5), 0.0);
    ASSERT_EQ(m.learn(x, y), LearnResult::SampleLearning) << i;
    const Eigen::VectorXd k = kvec(x);
    p += k * k.transpose();
    b += k * (y - prior).transpose();
  }
  EXPECT_EQ(m.stats().sample_learning - absorbed_before, 300);
  EXPECT_EQ(m.inputs(), xe);
  const Eigen::MatrixXd s =
      kern.noiseVariance() * (k0 + kern.noiseVariance() * Eigen::MatrixXd::Identity(25, 25)) + p;
  const Eigen::MatrixXd w = s.llt().solve(b);
  Eigen::VectorXd mu(2), var(2);
  double worst = 0;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d x(uniform(), uniform(), uniform());
    m.predict(x, mu, var);
    const Eigen::Vector2d batch = prior + w.transpose() * kvec(x);
    worst = std::max(worst, (mu - batch).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-8);
}

// 10,000 mixed updates in the sparse posterior, with a large and a small noise: K^-1 stays
// exact, and the incrementally updated W = (sigma_n^2 K + P)^-1 B equals the one a loaded copy
// computes from P and B by a fresh Cholesky factorization; with and without forgetting.
// The stream drifts over 8 times the queried volume and back, and the 60 elements follow it:
// without forgetting, the sums over elements that came and went outweigh the present ones
// (measured 0.032 against the targets' 0.0045), with a memory of 1000 samples it is as
// accurate as the targets (0.0051); a broken projection gives errors of order 1.
TEST(SogprSparse, MixedStreamKeepsTheInverseAndTheWeightsExact) {
  for (const double noise : {0.05, 0.003}) {
    SogprOptions o;
    o.budget = 60;
    o.replacement = ReplacementType::Importance;
    o.delta_min = 0.12;
    o.posterior = SogprPosterior::Sparse;
    Sogpr m(3, 2, o, hyper(1.0, noise, 0.3));
    o.sparse_memory = 1000;
    Sogpr mm(3, 2, o, hyper(1.0, noise, 0.3));
    o.posterior = SogprPosterior::Targets;
    Sogpr t(3, 2, o, hyper(1.0, noise, 0.3));
    learnDriftingStream(11, {&m, &mm, &t});
    double err[3] = {0, 0, 0};
    for (Sogpr* s : {&m, &mm}) {
      EXPECT_GT(s->stats().replaced, 500);
      EXPECT_GT(s->stats().sample_learning, 1000);
      EXPECT_LT(testing::relativeInverseError(*s), 1e-8);
      const Sogpr fresh = Sogpr::fromBytes(s->toBytes(), "copy");
      SplitMix64 rng(12);
      Eigen::VectorXd mu(2), v(2), mu2(2), v2(2);
      double worst = 0;
      for (int i = 0; i < 50; ++i) {
        const Eigen::Vector3d x(rng.uniform(), rng.uniform(), rng.uniform());
        s->predict(x, mu, v);
        fresh.predict(x, mu2, v2);
        worst = std::max(worst, (mu - mu2).cwiseAbs().maxCoeff());
      }
      EXPECT_LT(worst, 1e-7) << "noise " << noise;
    }
    int which = 0;
    for (Sogpr* s : {&m, &mm, &t}) {
      SplitMix64 rng(12);
      Eigen::VectorXd mu(2), v(2);
      for (int i = 0; i < 50; ++i) {
        const Eigen::Vector3d x(rng.uniform(), rng.uniform(), rng.uniform());
        s->predict(x, mu, v);
        err[which] += (mu - target(x)).squaredNorm() / 100;
      }
      ++which;
    }
    EXPECT_LT(err[0], 0.1) << "noise " << noise;
    EXPECT_LT(err[1], 1.5 * err[2])
        << "noise " << noise << ": forgetting " << err[1] << ", targets " << err[2];
    EXPECT_LT(err[1], 0.5 * err[0]) << "noise " << noise;
  }
}

// The sparse posterior keeps what the targets forget: on a noisy stream over one interval its
// error keeps falling with more samples (measured: 1.5e-3 after 100, 1.1e-4 after 3000), while
// eq. 6.8's averaged targets settle at the noise of a 1 - alpha_mem exponential average
// (1.1e-3 after 3000).
TEST(SogprSparse, MoreSamplesOfARegionMakeItMoreAccurate) {
  std::vector<std::pair<double, double>> errors;  // after 100 and after 3000 samples
  for (const SogprPosterior post : {SogprPosterior::Targets, SogprPosterior::Sparse}) {
    SogprOptions o;
    o.budget = 30;
    o.delta_min = 0.05;
    o.replacement = ReplacementType::Importance;
    o.posterior = post;
    Sogpr m(1, 1, o, hyper(1.0, 0.2, 0.3));
    SplitMix64 rng(3);
    Eigen::VectorXd x(1), y(1), mu(1), var(1);
    auto err = [&] {
      double e = 0;
      for (int i = 0; i <= 50; ++i) {
        x(0) = i / 50.0;
        m.predict(x, mu, var);
        e += std::pow(mu(0) - std::sin(6 * x(0)), 2);
      }
      return e / 51;
    };
    double after_100 = 0;
    for (int i = 0; i < 3000; ++i) {
      x(0) = rng.uniform();
      y(0) = std::sin(6 * x(0)) + 0.2 * (2 * rng.uniform() - 1) * std::sqrt(3.0);
      m.learn(x, y);
      if (i == 99) after_100 = err();
    }
    errors.push_back({after_100, err()});
  }
  const auto& targets = errors[0];
  const auto& sparse = errors[1];
  EXPECT_LT(sparse.second, 0.2 * sparse.first) << sparse.first << " -> " << sparse.second;
  EXPECT_LT(sparse.second, 0.25 * targets.second)
      << "sparse " << sparse.second << ", targets " << targets.second;
}

TEST(Sogpr, RejectsBadInput) {
  EXPECT_THROW(Sogpr(0, 1), std::invalid_argument);
  EXPECT_THROW(Sogpr(2, 1, SogprOptions(), hyper(1, 0, 1)), std::invalid_argument);
  for (const SogprPosterior p : {SogprPosterior::Targets, SogprPosterior::Sparse})
    EXPECT_EQ(parseSogprPosterior(toString(p), "test"), p);
  try {
    parseSogprPosterior("dense", "run: --model-posterior");
    ADD_FAILURE() << "no error for an unknown posterior";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run: --model-posterior"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'dense'"), std::string::npos) << e.what();
  }
  SogprOptions sparse_window;
  sparse_window.posterior = SogprPosterior::Sparse;  // with the default sliding window
  EXPECT_THROW(Sogpr(2, 1, sparse_window), std::invalid_argument);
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
