// RegressionEval: k-fold cross-validation of SOGPR, the exact GP or I-SSGPR on a numeric data set,
// with min-max scaling to [0, 1], as in thesis 6.3 (MSE on scaled outputs, nMSE, time per sample).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "adaptation/gp_kernel.h"
#include "adaptation/marginal_likelihood.h"
#include "adaptation/sogpr.h"
#include "adaptation/split_mix64.h"

namespace ebba::adaptation {

// Maps every column linearly to [0, 1] (constant columns to 0).
struct MinMaxScaler {
  Eigen::RowVectorXd lo, hi;
  void fit(const Eigen::MatrixXd& rows);
  Eigen::MatrixXd apply(const Eigen::MatrixXd& rows) const;
};

// SOGPR (thesis 6.2), the exact GP (with max_train: a GP on a random subset), and I-SSGPR
// (adaptation/issgpr.h), a published incremental baseline of constant cost per sample.
enum class RegressModel { Sogpr, Exact, Issgpr };

struct RegressOptions {
  RegressModel model = RegressModel::Sogpr;
  SogprOptions sogpr;
  GpHyperparameters hyper;  // start values (lengthscales of size 1 or D)
  bool ard = false;         // one lengthscale per input (else shared, as eq. 6.2)
  bool optimize_hyper = false;
  int hyper_subset = 500;  // exact GP: ML fit on this many random training points
  HyperOptOptions hyper_opt;
  int max_train = 0;          // exact GP: random subset of the training fold (0: all)
  int issgpr_features = 200;  // I-SSGPR: D random Fourier features (2D basis functions)
  int folds = 5;
  int only_fold = -1;  // >= 0: evaluate this fold only
  std::uint64_t seed = 0;
  bool predict_variance = true;
};

struct FoldResult {
  int fold = 0;
  int n_train = 0;
  int n_test = 0;
  double mse01 = 0;                  // MSE over all outputs, outputs on the [0, 1] scale
  double nmse = 0;                   // mean over outputs of MSE / variance of the test outputs
  double train_us_per_sample = 0;    // all training time, hyperparameter fit included
  double hyper_us = 0;               // of which the hyperparameter fit (total, not per sample)
  double predict_us_per_sample = 0;  // mean and variance of all outputs
  int model_size = 0;
  GpHyperparameters hyper;
  // Exact GP: log p(Y | X, theta) of the fitted hyperparameters on the whole training fold
  // (eq. 6.20 summed over the outputs, outputs centred), for comparison with other GP fits;
  // NaN for the other models.
  double log_marginal_likelihood = std::numeric_limits<double>::quiet_NaN();
  SogprStats sogpr;
};

struct RegressReport {
  std::vector<FoldResult> folds;
  double mse01 = 0, nmse = 0, train_us_per_sample = 0, predict_us_per_sample = 0;  // means
};

class RegressionEval {
 public:
  // data: one sample per row, the first `inputs` columns inputs, the rest outputs.
  static RegressReport crossValidate(const Eigen::MatrixXd& data, int inputs,
                                     const RegressOptions& options);
  // The fold of each row (0 .. folds-1) as crossValidate assigns them for this seed: a shuffled
  // KFold (the first rows % folds folds one row longer), so another tool can use the same split.
  static std::vector<int> foldOfRows(int rows, int folds, std::uint64_t seed);
  // Scores predictions of scaled outputs.
  static void score(const Eigen::MatrixXd& truth, const Eigen::MatrixXd& pred, double* mse,
                    double* nmse);
};

}  // namespace ebba::adaptation
