// ExactGp: the reference Gaussian process (same kernel as SOGPR, eq. 6.2) solved exactly by
// Cholesky on all its training data, with hyperparameters fitted by maximum likelihood.
#pragma once

#include <Eigen/Dense>

#include "adaptation/gp_kernel.h"
#include "adaptation/marginal_likelihood.h"

namespace ebba::adaptation {

class ExactGp {
 public:
  explicit ExactGp(const GpHyperparameters& hyper = GpHyperparameters());

  // x: N x D (one sample per row), y: N x A. The prior mean is the column mean of y unless
  // center_outputs is false (then 0). Throws std::runtime_error if K is singular even with jitter.
  void fit(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, bool center_outputs = true);
  // Means (N x A) of eq. 6.3 for every row of x; variances (eq. 6.4, latent, shared by all
  // outputs) if variance != nullptr.
  void predict(const Eigen::MatrixXd& x, Eigen::MatrixXd& mean,
               Eigen::VectorXd* variance = nullptr) const;

  // Maximum likelihood hyperparameters (eq. 6.20-6.25) on x (N x D), y (N x A), centred as fit()
  // centres them.
  static HyperOptResult optimizeHyperparameters(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                                                const GpHyperparameters& start,
                                                const HyperOptOptions& options = HyperOptOptions(),
                                                bool center_outputs = true);

  const GpHyperparameters& hyperparameters() const { return kernel_.hyper(); }
  double logMarginalLikelihood() const { return lml_; }
  double jitter() const { return jitter_; }
  int size() const { return static_cast<int>(xs_.cols()); }

 private:
  GpHyperparameters hyper_;
  RbfKernel kernel_;
  Eigen::MatrixXd xs_;     // D x N scaled training inputs
  Eigen::MatrixXd alpha_;  // N x A
  Eigen::VectorXd mean_;   // prior mean, A
  Eigen::LLT<Eigen::MatrixXd> llt_;
  double lml_ = 0;
  double jitter_ = 0;
};

}  // namespace ebba::adaptation
