// Pso: Particle Swarm Optimization (Eberhart and Kennedy 1995) with a global-best swarm and the
// SPSO constriction constants, behind the ask/tell interface; the second optimizer of the
// model-based configurator (thesis 6.1).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "adaptation/optimizer.h"
#include "adaptation/split_mix64.h"

namespace ebba::adaptation {

struct PsoOptions {
  int particles = 0;                // <= 0: 10 + 2 sqrt(n) (SPSO 2007)
  double inertia = 0.7213475204;    // damping w = 1 / (2 ln 2)
  double cognitive = 1.1931471806;  // attraction to the particle's best, 0.5 + ln 2
  double social = 1.1931471806;     // attraction to the swarm's best
  Eigen::VectorXd x0;               // unbounded problems: swarm starts around x0 +- spread
  double spread = 1.0;
  int stall_iterations = 0;  // > 0: stop (TolFun) after this many without improvement
  double stall_tolerance = 1e-12;
  std::uint64_t seed = 1;
};

class Pso : public AskTellOptimizer {
 public:
  Pso(int dim, const PsoOptions& options, const Box& box = Box(),
      const OptimizerBudget& budget = OptimizerBudget());

  const std::vector<Eigen::VectorXd>& ask() override;
  void tell(const std::vector<double>& costs) override;

  int particles() const { return static_cast<int>(x_.size()); }

 private:
  PsoOptions o_;
  SplitMix64 rng_;
  std::vector<Eigen::VectorXd> x_, v_, pbest_;
  std::vector<double> pbest_f_;
  Eigen::VectorXd gbest_;
  double gbest_f_;
  Eigen::VectorXd vmax_;
  int stall_ = 0;
  bool first_ = true, asked_ = false;
};

}  // namespace ebba::adaptation
