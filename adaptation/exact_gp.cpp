#include "adaptation/exact_gp.h"

#include <cmath>
#include <stdexcept>

namespace ebba::adaptation {

ExactGp::ExactGp(const GpHyperparameters& hyper) : hyper_(hyper), kernel_(hyper, 1) {}

void ExactGp::fit(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, bool center_outputs) {
  if (x.rows() != y.rows() || x.rows() == 0)
    throw std::invalid_argument("ExactGp::fit: x and y must have the same, nonzero row count");
  kernel_ = RbfKernel(hyper_, static_cast<int>(x.cols()));
  xs_ = kernel_.scaleColumns(x.transpose());
  mean_ = center_outputs ? Eigen::VectorXd(y.colwise().mean().transpose())
                         : Eigen::VectorXd::Zero(y.cols());
  const Eigen::MatrixXd yc = y.rowwise() - mean_.transpose();
  Eigen::MatrixXd k = kernel_.matrix(xs_);
  llt_.compute(k);
  jitter_ = 0;
  double jitter = 1e-10 * kernel_.diagonal();
  while (llt_.info() != Eigen::Success && jitter < kernel_.diagonal()) {
    k.diagonal().array() += jitter - jitter_;
    jitter_ = jitter;
    llt_.compute(k);
    jitter *= 10;
  }
  if (llt_.info() != Eigen::Success) throw std::runtime_error("ExactGp: kernel matrix singular");
  alpha_ = llt_.solve(yc);
  const double n = static_cast<double>(x.rows());
  const double a = static_cast<double>(y.cols());
  lml_ = -0.5 * (yc.array() * alpha_.array()).sum() -
         a * llt_.matrixLLT().diagonal().array().log().sum() - 0.5 * a * n * std::log(2 * M_PI);
}

void ExactGp::predict(const Eigen::MatrixXd& x, Eigen::MatrixXd& mean,
                      Eigen::VectorXd* variance) const {
  if (xs_.cols() == 0) throw std::logic_error("ExactGp::predict before fit");
  const Eigen::MatrixXd qs = kernel_.scaleColumns(x.transpose());
  const Eigen::MatrixXd ks = kernel_.cross(xs_, qs);  // N x Q
  mean.noalias() = ks.transpose() * alpha_;           // eq. 6.3
  mean.rowwise() += mean_.transpose();
  if (variance) {
    // Eq. 6.4 with K = L L^T: k_** - |L^-1 k_*|^2.
    const Eigen::MatrixXd v = llt_.matrixL().solve(ks);
    *variance = (kernel_.signalVariance() - v.colwise().squaredNorm().array()).cwiseMax(0.0);
  }
}

HyperOptResult ExactGp::optimizeHyperparameters(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                                                const GpHyperparameters& start,
                                                const HyperOptOptions& options,
                                                bool center_outputs) {
  Eigen::MatrixXd yc = y;
  if (center_outputs) yc.rowwise() -= y.colwise().mean();
  const MarginalLikelihood ml(x.transpose(), yc);
  return ml.maximize(start, options);
}

}  // namespace ebba::adaptation
