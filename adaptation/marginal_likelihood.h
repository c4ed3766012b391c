// MarginalLikelihood: the log marginal likelihood of a GP with the kernel of eq. 6.2 (eq. 6.20),
// summed over A outputs that share one kernel, with its analytic gradient (eq. 6.22-6.25), and
// the gradient ascent of eq. 6.21 that fits the hyperparameters to data.
#pragma once

#include <Eigen/Dense>

#include "adaptation/gp_kernel.h"

namespace ebba::adaptation {

struct LikelihoodValue {
  double value = 0;          // log p(Y | X, theta), eq. 6.20 summed over outputs
  Eigen::VectorXd grad_log;  // d value / d log(theta) = theta * eq. 6.22, order of toLog()
  bool ok = false;           // false if K was not positive definite
};

struct HyperOptOptions {
  int max_iterations = 60;
  double initial_step = 0.2;    // initial learning rate alpha_l (per hyperparameter, log space)
  double tolerance = 1e-6;      // stop when the relative gain over 5 iterations is below this
  double min_noise_std = 1e-3;  // lower bound on sigma_n (keeps K well conditioned)
  double max_noise_std = 10.0;
  double min_lengthscale = 1e-2;
  double max_lengthscale = 1e3;
  double min_signal_std = 1e-3;
  double max_signal_std = 1e3;
};

struct HyperOptResult {
  GpHyperparameters hyper;
  double log_likelihood = 0;
  int iterations = 0;
  int evaluations = 0;
};

class MarginalLikelihood {
 public:
  // x: D x n inputs (one sample per column, not scaled); y: n x A outputs (prior mean removed).
  MarginalLikelihood(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y);

  // Eq. 6.20 and its gradient (eq. 6.22 with eq. 6.23-6.25, taken w.r.t. log theta).
  LikelihoodValue evaluate(const GpHyperparameters& hyper, bool with_gradient = true) const;
  // Gradient w.r.t. theta itself, exactly as eq. 6.23-6.25 ([sigma_f, sigma_n, l...]).
  Eigen::VectorXd gradient(const GpHyperparameters& hyper) const;

  // Gradient ascent (eq. 6.21) in log space with a per-hyperparameter learning rate that grows
  // while the gradient keeps its sign and halves when it flips (Rprop), inside the bounds.
  HyperOptResult maximize(const GpHyperparameters& start, const HyperOptOptions& options) const;

 private:
  Eigen::MatrixXd x_;
  Eigen::MatrixXd y_;
};

}  // namespace ebba::adaptation
