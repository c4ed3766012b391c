#include "adaptation/optimizer.h"

#include <stdexcept>

namespace ebba::adaptation {

const char* toString(StopReason r) {
  switch (r) {
    case StopReason::None:
      return "none";
    case StopReason::MaxEvaluations:
      return "max_evaluations";
    case StopReason::WallClock:
      return "wall_clock";
    case StopReason::TargetReached:
      return "target_reached";
    case StopReason::TolFun:
      return "tolfun";
    case StopReason::TolX:
      return "tolx";
    case StopReason::Numerical:
      return "numerical";
  }
  return "?";
}

Eigen::VectorXd Box::clip(const Eigen::VectorXd& x) const {
  if (!bounded()) return x;
  return x.cwiseMax(lower).cwiseMin(upper);
}

bool Box::contains(const Eigen::VectorXd& x) const {
  if (!bounded()) return true;
  return (x.array() >= lower.array()).all() && (x.array() <= upper.array()).all();
}

AskTellOptimizer::AskTellOptimizer(int dim, const Box& box, const OptimizerBudget& budget)
    : dim_(dim), box_(box), budget_(budget), start_(std::chrono::steady_clock::now()) {
  if (dim < 1) throw std::invalid_argument("optimizer: dimension must be >= 1");
  if (box.bounded()) {
    if (box.lower.size() != dim || box.upper.size() != dim)
      throw std::invalid_argument("optimizer: bounds must have the dimension of the problem");
    if ((box.upper.array() <= box.lower.array()).any())
      throw std::invalid_argument("optimizer: upper bound must exceed lower bound");
  }
  best_x_ = Eigen::VectorXd::Zero(dim);
}

double AskTellOptimizer::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool AskTellOptimizer::done() {
  if (reason_ == StopReason::None && budget_.max_seconds > 0 &&
      elapsedSeconds() >= budget_.max_seconds)
    reason_ = StopReason::WallClock;
  return reason_ != StopReason::None;
}

void AskTellOptimizer::record(const std::vector<Eigen::VectorXd>& xs,
                              const std::vector<double>& costs) {
  if (xs.size() != costs.size())
    throw std::invalid_argument("optimizer: tell() needs one cost per asked candidate");
  for (size_t i = 0; i < xs.size(); ++i) {
    ++evaluations_;
    if (costs[i] < best_f_) {
      best_f_ = costs[i];
      best_x_ = xs[i];
    }
  }
  if (best_f_ <= budget_.target) stop(StopReason::TargetReached);
  if (budget_.max_evaluations > 0 && evaluations_ >= budget_.max_evaluations)
    stop(StopReason::MaxEvaluations);
  done();
}

StopReason AskTellOptimizer::minimize(const std::function<double(const Eigen::VectorXd&)>& cost) {
  return minimizeBatch([&cost](const std::vector<Eigen::VectorXd>& xs, std::vector<double>& f) {
    for (size_t i = 0; i < xs.size(); ++i) f[i] = cost(xs[i]);
  });
}

StopReason AskTellOptimizer::minimizeBatch(
    const std::function<void(const std::vector<Eigen::VectorXd>&, std::vector<double>&)>& costs) {
  std::vector<double> f;
  while (!done()) {
    const std::vector<Eigen::VectorXd>& xs = ask();
    f.resize(xs.size());
    costs(xs, f);
    tell(f);
  }
  return stopReason();
}

}  // namespace ebba::adaptation
