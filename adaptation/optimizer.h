// AskTellOptimizer: the black-box minimizer interface of the model-based configurator (thesis
// 6.1): ask for candidates, tell their costs, stop on a wall-clock or evaluation budget.
#pragma once

#include <chrono>
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Dense>

namespace ebba::adaptation {

enum class StopReason {
  None,            // still running
  MaxEvaluations,  // evaluation budget used up
  WallClock,       // wall-clock budget used up
  TargetReached,   // best cost <= target
  TolFun,          // costs no longer change (CMA-ES tolfun / PSO stagnation)
  TolX,            // search distribution collapsed (CMA-ES tolx)
  Numerical,       // covariance degenerate (CMA-ES condition number)
};
const char* toString(StopReason r);

struct OptimizerBudget {
  long long max_evaluations = 0;  // 0: unlimited
  double max_seconds = 0;         // 0: unlimited
  double target = -std::numeric_limits<double>::infinity();
};

// Box bounds; empty vectors mean unbounded.
struct Box {
  Eigen::VectorXd lower, upper;
  bool bounded() const { return lower.size() > 0; }
  Eigen::VectorXd clip(const Eigen::VectorXd& x) const;
  bool contains(const Eigen::VectorXd& x) const;
};

class AskTellOptimizer {
 public:
  AskTellOptimizer(int dim, const Box& box, const OptimizerBudget& budget);
  virtual ~AskTellOptimizer() = default;

  // The candidates to evaluate next (all inside the box).
  virtual const std::vector<Eigen::VectorXd>& ask() = 0;
  // Their costs, in the order of the last ask().
  virtual void tell(const std::vector<double>& costs) = 0;

  // True once a stop criterion holds (the wall clock is read here).
  bool done();
  StopReason stopReason() const { return reason_; }
  const Eigen::VectorXd& best() const { return best_x_; }
  double bestCost() const { return best_f_; }
  long long evaluations() const { return evaluations_; }
  int dim() const { return dim_; }
  double elapsedSeconds() const;

  // Runs ask/tell until done(); returns the reason it stopped.
  StopReason minimize(const std::function<double(const Eigen::VectorXd&)>& cost);
  // The same with the costs of a whole ask() at once (costs sized to the candidates).
  StopReason minimizeBatch(
      const std::function<void(const std::vector<Eigen::VectorXd>&, std::vector<double>&)>& costs);

 protected:
  // Book-keeping shared by all optimizers: counts, best-so-far, budget and target.
  void record(const std::vector<Eigen::VectorXd>& xs, const std::vector<double>& costs);
  void stop(StopReason r) {
    if (reason_ == StopReason::None) reason_ = r;
  }
  int dim_;
  Box box_;
  OptimizerBudget budget_;

 private:
  std::chrono::steady_clock::time_point start_;
  StopReason reason_ = StopReason::None;
  Eigen::VectorXd best_x_;
  double best_f_ = std::numeric_limits<double>::infinity();
  long long evaluations_ = 0;
};

}  // namespace ebba::adaptation
