#include "adaptation/regression_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "adaptation/exact_gp.h"
#include "adaptation/issgpr.h"

namespace ebba::adaptation {

namespace {
using Clock = std::chrono::steady_clock;
double usSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}
Eigen::MatrixXd rowsOf(const Eigen::MatrixXd& m, const std::vector<int>& idx) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(idx.size()), m.cols());
  for (size_t i = 0; i < idx.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(idx[i]);
  return out;
}
}  // namespace

void MinMaxScaler::fit(const Eigen::MatrixXd& rows) {
  lo = rows.colwise().minCoeff();
  hi = rows.colwise().maxCoeff();
}

Eigen::MatrixXd MinMaxScaler::apply(const Eigen::MatrixXd& rows) const {
  Eigen::MatrixXd out(rows.rows(), rows.cols());
  for (Eigen::Index c = 0; c < rows.cols(); ++c) {
    const double span = hi(c) - lo(c);
    out.col(c) = span > 0 ? Eigen::VectorXd((rows.col(c).array() - lo(c)) / span)
                          : Eigen::VectorXd::Zero(rows.rows());
  }
  return out;
}

void RegressionEval::score(const Eigen::MatrixXd& truth, const Eigen::MatrixXd& pred, double* mse,
                           double* nmse) {
  const Eigen::ArrayXXd err = (truth - pred).array().square();
  *mse = err.mean();
  const Eigen::RowVectorXd mean = truth.colwise().mean();
  const Eigen::ArrayXd var = (truth.rowwise() - mean).array().square().colwise().mean().transpose();
  const Eigen::ArrayXd per_output = err.colwise().mean().transpose();
  *nmse = (per_output / var.max(1e-300)).mean();
}

namespace {

// Fold f's rows in the shuffled order: [lo, hi). Sizes as scikit-learn's KFold: the first
// rows % folds folds get one extra row.
std::pair<int, int> foldRange(int rows, int folds, int f) {
  const int base = rows / folds, extra = rows % folds;
  const int lo = f * base + std::min(f, extra);
  return {lo, lo + base + (f < extra ? 1 : 0)};
}

}  // namespace

std::vector<int> RegressionEval::foldOfRows(int rows, int folds, std::uint64_t seed) {
  if (folds < 2 || folds > rows) throw std::invalid_argument("foldOfRows: bad fold count");
  const std::vector<int> perm = randomPermutation(rows, seed);
  std::vector<int> fold(static_cast<size_t>(rows), -1);
  for (int f = 0; f < folds; ++f) {
    const auto [lo, hi] = foldRange(rows, folds, f);
    for (int i = lo; i < hi; ++i) fold[static_cast<size_t>(perm[static_cast<size_t>(i)])] = f;
  }
  return fold;
}

RegressReport RegressionEval::crossValidate(const Eigen::MatrixXd& data, int inputs,
                                            const RegressOptions& o) {
  const int rows = static_cast<int>(data.rows());
  const int outs = static_cast<int>(data.cols()) - inputs;
  if (inputs < 1 || outs < 1) throw std::invalid_argument("crossValidate: bad input count");
  if (o.folds < 2 || o.folds > rows) throw std::invalid_argument("crossValidate: bad fold count");
  MinMaxScaler scaler;
  scaler.fit(data);
  const Eigen::MatrixXd scaled = scaler.apply(data);
  const std::vector<int> perm = randomPermutation(rows, o.seed);
  GpHyperparameters start = o.hyper;
  if (o.ard && start.lengthscales.size() == 1)
    start.lengthscales = Eigen::VectorXd::Constant(inputs, start.lengthscales(0));

  RegressReport report;
  for (int f = 0; f < o.folds; ++f) {
    if (o.only_fold >= 0 && f != o.only_fold) continue;
    const auto [lo, hi] = foldRange(rows, o.folds, f);
    std::vector<int> test(perm.begin() + lo, perm.begin() + hi), train;
    train.insert(train.end(), perm.begin(), perm.begin() + lo);
    train.insert(train.end(), perm.begin() + hi, perm.end());
    SplitMix64 rng(o.seed * 1000003ull + static_cast<std::uint64_t>(f) + 1);
    if (o.model == RegressModel::Exact && o.max_train > 0 &&
        o.max_train < static_cast<int>(train.size())) {
      std::vector<int> p = randomPermutation(static_cast<int>(train.size()), rng.next());
      std::vector<int> sub;
      for (int i = 0; i < o.max_train; ++i) sub.push_back(train[p[i]]);
      train = sub;
    }
    const Eigen::MatrixXd tr = rowsOf(scaled, train), te = rowsOf(scaled, test);
    const Eigen::MatrixXd xtr = tr.leftCols(inputs), ytr = tr.rightCols(outs);
    const Eigen::MatrixXd xte = te.leftCols(inputs), yte = te.rightCols(outs);
    FoldResult fr;
    fr.fold = f;
    fr.n_train = static_cast<int>(train.size());
    fr.n_test = static_cast<int>(test.size());
    Eigen::MatrixXd pred(xte.rows(), outs);

    if (o.model == RegressModel::Exact) {
      const auto t0 = Clock::now();
      GpHyperparameters h = start;
      if (o.optimize_hyper) {
        const int ns = std::min<int>(o.hyper_subset, static_cast<int>(xtr.rows()));
        const std::vector<int> p = randomPermutation(static_cast<int>(xtr.rows()), rng.next());
        const std::vector<int> sub(p.begin(), p.begin() + ns);
        h = ExactGp::optimizeHyperparameters(rowsOf(xtr, sub), rowsOf(ytr, sub), h, o.hyper_opt)
                .hyper;
        fr.hyper_us = usSince(t0);
      }
      ExactGp gp(h);
      gp.fit(xtr, ytr);
      fr.train_us_per_sample = usSince(t0) / fr.n_train;
      const auto t1 = Clock::now();
      Eigen::VectorXd var;
      gp.predict(xte, pred, o.predict_variance ? &var : nullptr);
      fr.predict_us_per_sample = usSince(t1) / fr.n_test;
      fr.model_size = gp.size();
      fr.hyper = gp.hyperparameters();
      const Eigen::MatrixXd yc = ytr.rowwise() - ytr.colwise().mean();
      fr.log_marginal_likelihood =
          MarginalLikelihood(xtr.transpose(), yc).evaluate(fr.hyper, false).value;
    } else if (o.model == RegressModel::Issgpr) {
      // Hyperparameters as given (o.optimize_hyper is not I-SSGPR's: fit them beforehand).
      IncrementalSsgpr model(inputs, outs, o.issgpr_features, start, rng.next());
      model.setPriorMean(ytr.colwise().mean().transpose());
      const auto t0 = Clock::now();
      for (Eigen::Index i = 0; i < xtr.rows(); ++i)
        model.learn(xtr.row(i).transpose(), ytr.row(i).transpose());
      fr.train_us_per_sample = usSince(t0) / fr.n_train;
      Eigen::VectorXd mean(outs), x(inputs);
      double var = 0.0;
      const auto t1 = Clock::now();
      for (Eigen::Index i = 0; i < xte.rows(); ++i) {
        x = xte.row(i).transpose();
        model.predict(x, mean, o.predict_variance ? &var : nullptr);
        pred.row(i) = mean.transpose();
      }
      fr.predict_us_per_sample = usSince(t1) / fr.n_test;
      fr.model_size = 2 * model.features();
      fr.hyper = start;
    } else {
      SogprOptions so = o.sogpr;
      if (o.optimize_hyper) {
        so.optimize_hyper_when_full = true;
        so.hyper_opt = o.hyper_opt;
      }
      Sogpr model(inputs, outs, so, start);
      model.setPriorMean(ytr.colwise().mean().transpose());
      const auto t0 = Clock::now();
      for (Eigen::Index i = 0; i < xtr.rows(); ++i)
        model.learn(xtr.row(i).transpose(), ytr.row(i).transpose());
      if (o.optimize_hyper && model.stats().hyper_optimizations == 0 && model.size() >= 2)
        model.optimizeHyperparameters();  // the kernel never filled up
      fr.hyper_us = model.stats().hyper_us;
      fr.train_us_per_sample = usSince(t0) / fr.n_train;
      Eigen::VectorXd mean(outs), var(outs), x(inputs);
      const auto t1 = Clock::now();
      for (Eigen::Index i = 0; i < xte.rows(); ++i) {
        x = xte.row(i).transpose();
        model.predict(x, mean, var);
        pred.row(i) = mean.transpose();
      }
      fr.predict_us_per_sample = usSince(t1) / fr.n_test;
      fr.model_size = model.size();
      fr.hyper = model.hyperparameters();
      fr.sogpr = model.stats();
    }
    score(yte, pred, &fr.mse01, &fr.nmse);
    report.folds.push_back(fr);
  }
  const double k = static_cast<double>(report.folds.size());
  for (const FoldResult& fr : report.folds) {
    report.mse01 += fr.mse01 / k;
    report.nmse += fr.nmse / k;
    report.train_us_per_sample += fr.train_us_per_sample / k;
    report.predict_us_per_sample += fr.predict_us_per_sample / k;
  }
  return report;
}

}  // namespace ebba::adaptation
