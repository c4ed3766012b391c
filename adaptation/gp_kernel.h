// RbfKernel: the squared-exponential kernel of thesis eq. 6.2 with the noise on the diagonal,
// shared (one lengthscale, as in the thesis) or ARD (one lengthscale per input).
#pragma once

#include <Eigen/Dense>

namespace ebba::adaptation {

// Hyperparameters theta of eq. 6.2: sigma_f, sigma_n and l (size 1: shared, size D: ARD).
struct GpHyperparameters {
  double signal_std = 1.0;  // sigma_f
  double noise_std = 0.05;  // sigma_n
  Eigen::VectorXd lengthscales = Eigen::VectorXd::Constant(1, 1.0);

  bool ard() const { return lengthscales.size() > 1; }
  // Optimization works on log(theta): [log sigma_f, log sigma_n, log l_1..l_L].
  Eigen::VectorXd toLog() const;
  static GpHyperparameters fromLog(const Eigen::VectorXd& log_theta);
  int count() const { return 2 + static_cast<int>(lengthscales.size()); }
};

// Kernel evaluation. Inputs are stored "scaled" (x_d / l_d) once, so that every kernel value is
// sigma_f^2 exp(-r^2 / 2) of the scaled squared distance r^2 (eq. 6.2); the Dirac noise term
// sigma_n^2 is added only on the diagonal of a kernel matrix (m = n).
class RbfKernel {
 public:
  RbfKernel() : RbfKernel(GpHyperparameters(), 1) {}
  RbfKernel(const GpHyperparameters& hyper, int input_dim);

  const GpHyperparameters& hyper() const { return hyper_; }
  int inputDim() const { return static_cast<int>(inv_l_.size()); }
  double signalVariance() const { return sf2_; }
  double noiseVariance() const { return sn2_; }
  // k(x, x) of the kernel matrix diagonal: sigma_f^2 + sigma_n^2.
  double diagonal() const { return sf2_ + sn2_; }
  bool shared() const { return shared_; }
  double sharedInvL2() const { return inv_l2_; }  // 1 / l^2 (shared lengthscale)
  const Eigen::VectorXd& inverseLengthscales() const { return inv_l_; }

  // x / l (per input).
  template <typename In, typename Out>
  void scale(const In& x, Out&& out) const {
    out = x.cwiseProduct(inv_l_);
  }
  // D x N scaled copy of D x N samples (one per column).
  Eigen::MatrixXd scaleColumns(const Eigen::MatrixXd& x) const;
  // Noise-free kernel value from the scaled squared distance.
  double fromScaledSqDist(double r2) const;

  // Kernel matrix of scaled samples (columns of xs): K_mn of eq. 6.2 including sigma_n^2 on the
  // diagonal. kf (optional) receives the noise-free part.
  Eigen::MatrixXd matrix(const Eigen::MatrixXd& xs, Eigen::MatrixXd* kf = nullptr) const;
  // Cross kernel (noise-free) between scaled samples a (D x Na) and b (D x Nb): Na x Nb.
  Eigen::MatrixXd cross(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) const;

 private:
  GpHyperparameters hyper_;
  Eigen::VectorXd inv_l_;
  double sf2_ = 1.0;
  double sn2_ = 0.0;
  double inv_l2_ = 1.0;
  bool shared_ = true;
};

// Squared distances between all columns of a (D x Na) and b (D x Nb), clamped at 0.
Eigen::MatrixXd pairwiseSqDist(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace ebba::adaptation
