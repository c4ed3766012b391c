#include "adaptation/gp_kernel.h"

#include <cmath>
#include <stdexcept>

namespace ebba::adaptation {

Eigen::VectorXd GpHyperparameters::toLog() const {
  Eigen::VectorXd t(count());
  t(0) = std::log(signal_std);
  t(1) = std::log(noise_std);
  t.tail(lengthscales.size()) = lengthscales.array().log().matrix();
  return t;
}

GpHyperparameters GpHyperparameters::fromLog(const Eigen::VectorXd& log_theta) {
  if (log_theta.size() < 3) throw std::invalid_argument("GpHyperparameters: need >= 3 values");
  GpHyperparameters h;
  h.signal_std = std::exp(log_theta(0));
  h.noise_std = std::exp(log_theta(1));
  h.lengthscales = log_theta.tail(log_theta.size() - 2).array().exp().matrix();
  return h;
}

RbfKernel::RbfKernel(const GpHyperparameters& hyper, int input_dim) : hyper_(hyper) {
  if (input_dim < 1) throw std::invalid_argument("RbfKernel: input dimension must be >= 1");
  const auto nl = hyper.lengthscales.size();
  if (nl != 1 && nl != input_dim)
    throw std::invalid_argument("RbfKernel: need 1 (shared) or D (ARD) lengthscales");
  if (hyper.signal_std <= 0 || hyper.noise_std < 0 || (hyper.lengthscales.array() <= 0).any())
    throw std::invalid_argument("RbfKernel: hyperparameters must be positive");
  shared_ = nl == 1;
  inv_l_ = shared_ ? Eigen::VectorXd::Constant(input_dim, 1.0 / hyper.lengthscales(0))
                   : Eigen::VectorXd(hyper.lengthscales.cwiseInverse());
  inv_l2_ = inv_l_(0) * inv_l_(0);
  sf2_ = hyper.signal_std * hyper.signal_std;
  sn2_ = hyper.noise_std * hyper.noise_std;
}

Eigen::MatrixXd RbfKernel::scaleColumns(const Eigen::MatrixXd& x) const {
  return inv_l_.asDiagonal() * x;
}

double RbfKernel::fromScaledSqDist(double r2) const {
  return sf2_ * std::exp(-0.5 * r2);
}

Eigen::MatrixXd pairwiseSqDist(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  // |a|^2 + |b|^2 - 2 a.b; the cancellation error is far below the kernel's resolution.
  Eigen::MatrixXd d = -2.0 * (a.transpose() * b);
  d.colwise() += a.colwise().squaredNorm().transpose();
  d.rowwise() += b.colwise().squaredNorm();
  return d.cwiseMax(0.0);
}

Eigen::MatrixXd RbfKernel::matrix(const Eigen::MatrixXd& xs, Eigen::MatrixXd* kf) const {
  Eigen::MatrixXd k = pairwiseSqDist(xs, xs);
  k = (sf2_ * (-0.5 * k.array()).exp()).matrix();
  k = 0.5 * (k + k.transpose()).eval();  // exactly symmetric
  k.diagonal().setConstant(sf2_);        // r = 0 on the diagonal
  if (kf) *kf = k;
  k.diagonal().array() += sn2_;
  return k;
}

Eigen::MatrixXd RbfKernel::cross(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) const {
  return (sf2_ * (-0.5 * pairwiseSqDist(a, b).array()).exp()).matrix();
}

}  // namespace ebba::adaptation
