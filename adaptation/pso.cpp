#include "adaptation/pso.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ebba::adaptation {

Pso::Pso(int dim, const PsoOptions& o, const Box& box, const OptimizerBudget& budget)
    : AskTellOptimizer(dim, box, budget), o_(o), rng_(o.seed) {
  const int np =
      o.particles > 0 ? o.particles : 10 + static_cast<int>(std::floor(2 * std::sqrt(double(dim))));
  Eigen::VectorXd lo, hi;
  if (box.bounded()) {
    lo = box.lower;
    hi = box.upper;
  } else {
    const Eigen::VectorXd c = o.x0.size() == dim ? o.x0 : Eigen::VectorXd::Zero(dim);
    lo = c.array() - o.spread;
    hi = c.array() + o.spread;
  }
  vmax_ = hi - lo;
  x_.resize(np);
  v_.resize(np);
  for (int k = 0; k < np; ++k) {
    x_[k].resize(dim);
    v_[k].resize(dim);
    for (int i = 0; i < dim; ++i) {
      x_[k](i) = lo(i) + rng_.uniform() * (hi(i) - lo(i));
      v_[k](i) = 0.5 * (lo(i) + rng_.uniform() * (hi(i) - lo(i)) - x_[k](i));
    }
  }
  pbest_ = x_;
  pbest_f_.assign(np, std::numeric_limits<double>::infinity());
  gbest_ = x_[0];
  gbest_f_ = std::numeric_limits<double>::infinity();
}

const std::vector<Eigen::VectorXd>& Pso::ask() {
  if (!first_) {
    // v = w v + c1 r1 (p - x) + c2 r2 (g - x); x += v; the box stops a particle (and its
    // velocity component) at the wall.
    for (size_t k = 0; k < x_.size(); ++k) {
      for (int i = 0; i < dim_; ++i) {
        const double r1 = rng_.uniform(), r2 = rng_.uniform();
        double v = o_.inertia * v_[k](i) + o_.cognitive * r1 * (pbest_[k](i) - x_[k](i)) +
                   o_.social * r2 * (gbest_(i) - x_[k](i));
        v = std::max(-vmax_(i), std::min(vmax_(i), v));
        double x = x_[k](i) + v;
        if (box_.bounded()) {
          if (x < box_.lower(i)) x = box_.lower(i), v = 0;
          if (x > box_.upper(i)) x = box_.upper(i), v = 0;
        }
        x_[k](i) = x;
        v_[k](i) = v;
      }
    }
  }
  first_ = false;
  asked_ = true;
  return x_;
}

void Pso::tell(const std::vector<double>& costs) {
  if (!asked_) throw std::logic_error("Pso::tell without ask");
  if (costs.size() != x_.size()) throw std::invalid_argument("Pso::tell: one cost per particle");
  asked_ = false;
  record(x_, costs);
  const double before = gbest_f_;
  for (size_t k = 0; k < x_.size(); ++k) {
    if (costs[k] < pbest_f_[k]) {
      pbest_f_[k] = costs[k];
      pbest_[k] = x_[k];
    }
    if (costs[k] < gbest_f_) {
      gbest_f_ = costs[k];
      gbest_ = x_[k];
    }
  }
  if (o_.stall_iterations > 0) {
    const bool improved = before - gbest_f_ > o_.stall_tolerance * std::max(1.0, std::abs(before));
    stall_ = improved || !std::isfinite(before) ? 0 : stall_ + 1;
    if (stall_ >= o_.stall_iterations) stop(StopReason::TolFun);
  }
}

}  // namespace ebba::adaptation
