// Cmaes: the Covariance Matrix Adaptation Evolution Strategy (Hansen and Ostermeier 2001; the
// default parameters of Hansen's tutorial) behind the ask/tell interface, one of the two
// optimizers of the model-based configurator (thesis 6.1).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "adaptation/optimizer.h"
#include "adaptation/split_mix64.h"

namespace ebba::adaptation {

struct CmaesOptions {
  Eigen::VectorXd x0;      // start mean; empty: centre of the box (or 0)
  double sigma0 = 0;       // start step size; <= 0: 0.3 x mean box width (or 1)
  int population = 0;      // lambda; <= 0: 4 + floor(3 ln n)
  double tol_fun = 1e-11;  // stop when the best costs of recent generations span less
  double tol_x = 1e-11;    // stop when sigma * max(sqrt(diag C), |p_c|) is below this
  std::uint64_t seed = 1;
};

class Cmaes : public AskTellOptimizer {
 public:
  Cmaes(int dim, const CmaesOptions& options, const Box& box = Box(),
        const OptimizerBudget& budget = OptimizerBudget());

  const std::vector<Eigen::VectorXd>& ask() override;
  void tell(const std::vector<double>& costs) override;

  int population() const { return lambda_; }
  double sigma() const { return sigma_; }
  const Eigen::VectorXd& mean() const { return m_; }
  long long generation() const { return gen_; }

 private:
  void decompose();

  int lambda_, mu_;
  Eigen::VectorXd w_;
  double mueff_, cs_, ds_, cc_, c1_, cmu_, chin_;
  double tol_fun_, tol_x_;
  Eigen::VectorXd m_, ps_, pc_, d_;
  Eigen::MatrixXd c_, b_;
  double sigma_;
  long long gen_ = 0;
  SplitMix64 rng_;
  std::vector<Eigen::VectorXd> x_, y_;  // candidates and their steps (x - m) / sigma
  std::vector<double> best_history_;
  bool asked_ = false;
};

}  // namespace ebba::adaptation
