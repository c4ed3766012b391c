// IncrementalSsgpr: incremental sparse spectrum Gaussian process regression (I-SSGPR,
// Gijsberts and Metta, "Real-time model learning using Incremental Sparse Spectrum Gaussian
// Process Regression", Neural Networks 41, 2013; the features of Lazaro-Gredilla et al., JMLR
// 11, 2010). A baseline for thesis 6.3: the squared-exponential kernel of eq. 6.2 is approximated
// by D random Fourier features, phi(x) = sigma_f / sqrt(D) [cos(w_i . x), sin(w_i . x)]_i with
// w_i ~ N(0, diag(1 / l^2)), so that the GP becomes Bayesian linear regression on 2D features:
// A = Phi^T Phi + sigma_n^2 I, w = A^-1 Phi^T y. Every sample updates the Cholesky factor of A by
// a rank-one update, O(D^2), constant in the number of samples seen, like SOGPR's budget.
#pragma once

#include <cstdint>

#include <Eigen/Dense>

#include "adaptation/gp_kernel.h"

namespace ebba::adaptation {

class IncrementalSsgpr {
 public:
  // `features` is D (2D basis functions); the frequencies are drawn from `seed`.
  IncrementalSsgpr(int inputs, int outputs, int features, const GpHyperparameters& hyper,
                   std::uint64_t seed);

  // Outputs are learned relative to this mean (default 0).
  void setPriorMean(const Eigen::VectorXd& mean);
  // One sample: rank-one update of the Cholesky factor of A and of Phi^T y.
  void learn(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
  // Predictive mean (per output) and variance sigma_n^2 (1 + phi^T A^-1 phi) (shared by the
  // outputs, which share the features). Solves for the weights once after new samples.
  void predict(const Eigen::VectorXd& x, Eigen::VectorXd& mean, double* variance = nullptr) const;

  // The 2D basis functions phi(x).
  Eigen::VectorXd basis(const Eigen::VectorXd& x) const;
  int features() const { return static_cast<int>(omega_.rows()); }
  double noiseVariance() const { return noise_var_; }
  long long samples() const { return samples_; }

 private:
  Eigen::MatrixXd omega_;  // D x inputs: the frequencies, already divided by the lengthscales
  double scale_ = 1.0;     // sigma_f / sqrt(D)
  double noise_var_ = 0.0;
  Eigen::LLT<Eigen::MatrixXd> llt_;  // of A (2D x 2D)
  Eigen::MatrixXd b_;                // Phi^T (y - mean): 2D x outputs
  Eigen::VectorXd prior_mean_;
  mutable Eigen::MatrixXd weights_;  // A^-1 b, solved lazily
  mutable bool dirty_ = true;
  long long samples_ = 0;
};

}  // namespace ebba::adaptation
