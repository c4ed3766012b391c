#include "adaptation/issgpr.h"

#include <cmath>
#include <stdexcept>

#include "adaptation/split_mix64.h"

namespace ebba::adaptation {

IncrementalSsgpr::IncrementalSsgpr(int inputs, int outputs, int features,
                                   const GpHyperparameters& hyper, std::uint64_t seed) {
  if (inputs < 1 || outputs < 1 || features < 1)
    throw std::invalid_argument("IncrementalSsgpr: inputs, outputs and features must be >= 1");
  const Eigen::Index L = hyper.lengthscales.size();
  if (L != 1 && L != inputs)
    throw std::invalid_argument("IncrementalSsgpr: lengthscales must be 1 or one per input");
  // The spectral density of the SE kernel of eq. 6.2 is Gaussian with covariance diag(1 / l^2).
  SplitMix64 rng(seed);
  omega_.resize(features, inputs);
  for (int i = 0; i < features; ++i) {
    for (int d = 0; d < inputs; ++d)
      omega_(i, d) = rng.normal() / hyper.lengthscales(L == 1 ? 0 : d);
  }
  scale_ = hyper.signal_std / std::sqrt(static_cast<double>(features));
  noise_var_ = hyper.noise_std * hyper.noise_std;
  // A starts as sigma_n^2 I (the prior on the weights, eq. 5 of Gijsberts and Metta).
  const Eigen::Index m = 2 * features;
  llt_.compute(Eigen::MatrixXd::Identity(m, m) * noise_var_);
  b_ = Eigen::MatrixXd::Zero(m, outputs);
  prior_mean_ = Eigen::VectorXd::Zero(outputs);
}

void IncrementalSsgpr::setPriorMean(const Eigen::VectorXd& mean) {
  if (mean.size() != prior_mean_.size())
    throw std::invalid_argument("IncrementalSsgpr: prior mean of the wrong size");
  if (samples_ > 0) throw std::logic_error("IncrementalSsgpr: prior mean after learning");
  prior_mean_ = mean;
}

Eigen::VectorXd IncrementalSsgpr::basis(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd proj = omega_ * x;
  Eigen::VectorXd f(2 * proj.size());
  f.head(proj.size()) = proj.array().cos() * scale_;
  f.tail(proj.size()) = proj.array().sin() * scale_;
  return f;
}

void IncrementalSsgpr::learn(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  if (x.size() != omega_.cols() || y.size() != b_.cols())
    throw std::invalid_argument("IncrementalSsgpr: sample of the wrong size");
  const Eigen::VectorXd f = basis(x);
  llt_.rankUpdate(f, 1.0);
  b_.noalias() += f * (y - prior_mean_).transpose();
  ++samples_;
  dirty_ = true;
}

void IncrementalSsgpr::predict(const Eigen::VectorXd& x, Eigen::VectorXd& mean,
                               double* variance) const {
  if (dirty_) {
    weights_ = llt_.solve(b_);
    dirty_ = false;
  }
  const Eigen::VectorXd f = basis(x);
  mean = weights_.transpose() * f + prior_mean_;
  if (variance) {
    // sigma_n^2 (1 + phi^T A^-1 phi) with A = L L^T: |L^-1 phi|^2.
    const Eigen::VectorXd v = llt_.matrixL().solve(f);
    *variance = noise_var_ * (1.0 + v.squaredNorm());
  }
}

}  // namespace ebba::adaptation
