// The shared Sarcos check (thesis 6.3): SOGPR M = 200 with the Table 6.1 defaults, the exact GP
// on all training points, and the adaptation experiment of 6.3.3.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "adaptation/regression_eval.h"
#include "adaptation/sogpr.h"
#include "sarcos_fixture.h"

namespace ebba::adaptation {
namespace {

const Eigen::MatrixXd& sarcosRaw() {
  static const Eigen::MatrixXd m = CsvMatrix::load(testing::sarcosPath(), 28);
  return m;
}

// Fold 0 of the 5-fold split (seed 0), as `ebba regress --fold 0`.
TEST(Sarcos, SogprBudget200TableDefaultsFold0) {
  RegressOptions o;
  o.model = RegressModel::Sogpr;  // M = 200, delta_min = 0.3 (DD), alpha_mem = 0.9, SW, FT
  o.optimize_hyper = true;
  o.only_fold = 0;
  const RegressReport r = RegressionEval::crossValidate(sarcosRaw(), 21, o);
  ASSERT_EQ(r.folds.size(), 1u);
  EXPECT_EQ(r.folds[0].n_train, 3559);
  EXPECT_EQ(r.folds[0].model_size, 200);
  EXPECT_LE(r.mse01, 2e-3);
  EXPECT_GT(r.folds[0].sogpr.replaced, 0);
}

// SOGPR's sparse posterior (the elements as the basis of a posterior on every sample), with
// importance-based replacement and the adapted threshold (eq. 6.19): the README's figure is
// 6.51e-4 mean over the 5 folds (6.19e-4 on fold 0) against 9.53e-4 for the thesis' targets.
TEST(Sarcos, SogprSparsePosteriorBudget200Fold0) {
  RegressOptions o;
  o.model = RegressModel::Sogpr;
  o.sogpr.posterior = SogprPosterior::Sparse;
  o.sogpr.replacement = ReplacementType::Importance;
  o.sogpr.adapt_delta = true;
  o.sogpr.delta_min = 0.2;
  o.optimize_hyper = true;
  o.only_fold = 0;
  const RegressReport r = RegressionEval::crossValidate(sarcosRaw(), 21, o);
  ASSERT_EQ(r.folds.size(), 1u);
  EXPECT_EQ(r.folds[0].model_size, 200);
  EXPECT_GT(r.folds[0].sogpr.replaced, 0);
  EXPECT_LE(r.mse01, 6.5e-4);
  EXPECT_GE(r.mse01, 5.5e-4);  // it guards a quoted figure: a large change either way is news
}

TEST(Sarcos, ExactGpAllTrainingPointsFold0) {
  RegressOptions o;
  o.model = RegressModel::Exact;  // shared lengthscale, ML fit on 500 random training points
  o.optimize_hyper = true;
  o.only_fold = 0;
  o.predict_variance = false;
  const RegressReport r = RegressionEval::crossValidate(sarcosRaw(), 21, o);
  EXPECT_EQ(r.folds[0].model_size, 3559);
  EXPECT_LE(r.mse01, 4e-4);
}

// 6.3.3: stream 3000 samples (predict, then learn), then the same inputs with inverted outputs
// (1 - y on the [0, 1] scale). The rolling error must come back to within twice its level before
// the switch in at most 1000 samples.
TEST(Sarcos, AdaptsToInvertedOutputsWithin1000Samples) {
  const Eigen::MatrixXd& d = testing::sarcosScaled();
  const std::vector<int> order = randomPermutation(static_cast<int>(d.rows()), 1);
  SogprOptions so;
  so.optimize_hyper_when_full = true;
  Sogpr m(21, 7, so);
  m.setPriorMean(Eigen::VectorXd::Constant(7, 0.5));
  const int n = 3000, window = 100;
  std::vector<double> err;
  Eigen::VectorXd mu(7), var(7);
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < n; ++i) {
      const auto row = d.row(order[i]);
      Eigen::VectorXd y = row.tail(7).transpose();
      if (pass == 1) y = (1.0 - y.array()).matrix();
      m.predict(row.head(21).transpose(), mu, var);
      err.push_back((mu - y).cwiseAbs().mean());  // MAE over outputs, as Fig. 6.8
      m.learn(row.head(21).transpose(), y);
    }
  }
  auto rolling = [&](int end) {
    double s = 0;
    for (int k = end - window; k < end; ++k) s += err[k];
    return s / window;
  };
  double before = 0;  // level before the switch: mean MAE of the last 500 samples
  for (int k = n - 500; k < n; ++k) before += err[k] / 500;
  const double just_after = rolling(n + window);
  EXPECT_GT(just_after, 3 * before);  // the switch really hurts
  int recovered = -1;
  for (int k = n + window; k <= 2 * n; ++k) {
    if (rolling(k) <= 2 * before) {
      recovered = k - n;
      break;
    }
  }
  RecordProperty("mae_before", std::to_string(before));
  RecordProperty("samples_to_recover", recovered);
  std::printf("adaptation: MAE before %.4f, right after %.4f, recovered after %d samples\n", before,
              just_after, recovered);
  ASSERT_GT(recovered, 0);
  EXPECT_LE(recovered, 1000);
}

}  // namespace
}  // namespace ebba::adaptation
