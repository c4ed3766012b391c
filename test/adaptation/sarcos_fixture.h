// Shared helpers of the adaptation tests: the Sarcos data scaled to [0, 1] (loaded once) and a
// direct inverse of a SOGPR kernel matrix built independently from its stored inputs.
#pragma once

#include <string>

#include <Eigen/Dense>

#include "adaptation/csv_matrix.h"
#include "adaptation/gp_kernel.h"
#include "adaptation/regression_eval.h"
#include "adaptation/sogpr.h"

namespace ebba::adaptation::testing {

inline std::string sarcosPath() {
  return std::string(EBBA_SHARED_DATA_DIR) + "/sarcos_inv_test.csv";
}

inline const Eigen::MatrixXd& sarcosScaled() {
  static const Eigen::MatrixXd data = [] {
    MinMaxScaler s;
    const Eigen::MatrixXd raw = CsvMatrix::load(sarcosPath(), 28);
    s.fit(raw);
    return s.apply(raw);
  }();
  return data;
}

// K^-1 from scratch: kernel of the stored inputs (eq. 6.2), Cholesky, solve.
inline Eigen::MatrixXd directInverse(const Sogpr& m) {
  const RbfKernel k(m.hyperparameters(), m.inputDim());
  const Eigen::MatrixXd kk = k.matrix(k.scaleColumns(m.inputs()));
  return kk.llt().solve(Eigen::MatrixXd::Identity(kk.rows(), kk.cols()));
}

inline double relativeInverseError(const Sogpr& m) {
  const Eigen::MatrixXd direct = directInverse(m);
  return (m.inverse() - direct).norm() / direct.norm();
}

}  // namespace ebba::adaptation::testing
