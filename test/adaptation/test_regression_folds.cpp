// The split of `ebba regress` written out (--write-folds) is the split it evaluates, and the
// exact GP's reported log marginal likelihood is eq. 6.20 on that fold's training rows, so
// another tool (tools/gp_reference.py) can fit the same rows and compare.
#include <gtest/gtest.h>

#include <cmath>

#include "adaptation/marginal_likelihood.h"
#include "adaptation/regression_eval.h"
#include "adaptation/split_mix64.h"

using namespace ebba::adaptation;

TEST(RegressionFolds, FoldsPartitionTheRowsAsKFoldSizesThem) {
  const std::vector<int> f = RegressionEval::foldOfRows(23, 5, 7);
  ASSERT_EQ(f.size(), 23u);
  std::vector<int> count(5, 0);
  for (int v : f) {
    ASSERT_GE(v, 0);
    ASSERT_LT(v, 5);
    ++count[v];
  }
  EXPECT_EQ(count, (std::vector<int>{5, 5, 5, 4, 4}));  // 23 = 3 x 5 + 2 x 4
  EXPECT_NE(f, RegressionEval::foldOfRows(23, 5, 8));   // the seed shuffles
  EXPECT_EQ(f, RegressionEval::foldOfRows(23, 5, 7));
  EXPECT_THROW(RegressionEval::foldOfRows(3, 5, 0), std::invalid_argument);
}

TEST(RegressionFolds, TheExactGpsLikelihoodIsThatOfTheWrittenTrainingRows) {
  // y = sin(3 x1) + x2^2 with a little noise, 40 rows, 2 inputs, 1 output.
  SplitMix64 rng(3);
  Eigen::MatrixXd data(40, 3);
  for (int i = 0; i < 40; ++i) {
    const double a = rng.uniform(), b = rng.uniform();
    data.row(i) << a, b, std::sin(3 * a) + b * b + 0.01 * (rng.uniform() - 0.5);
  }
  RegressOptions o;
  o.model = RegressModel::Exact;
  o.folds = 4;
  o.seed = 11;
  o.only_fold = 2;
  o.predict_variance = false;
  const RegressReport r = RegressionEval::crossValidate(data, 2, o);
  ASSERT_EQ(r.folds.size(), 1u);
  ASSERT_TRUE(std::isfinite(r.folds[0].log_marginal_likelihood));
  // The same likelihood from the rows foldOfRows puts outside fold 2, scaled as regress does.
  const std::vector<int> fold = RegressionEval::foldOfRows(40, 4, 11);
  MinMaxScaler scaler;
  scaler.fit(data);
  const Eigen::MatrixXd scaled = scaler.apply(data);
  std::vector<int> train;
  for (int i = 0; i < 40; ++i)
    if (fold[i] != 2) train.push_back(i);
  ASSERT_EQ(static_cast<int>(train.size()), r.folds[0].n_train);
  Eigen::MatrixXd x(2, train.size());
  Eigen::MatrixXd y(train.size(), 1);
  for (size_t k = 0; k < train.size(); ++k) {
    x.col(k) = scaled.row(train[k]).head(2).transpose();
    y(k, 0) = scaled(train[k], 2);
  }
  y.array() -= y.mean();
  const double lml = MarginalLikelihood(x, y).evaluate(r.folds[0].hyper, false).value;
  EXPECT_NEAR(r.folds[0].log_marginal_likelihood, lml, 1e-9 * std::abs(lml));
}
