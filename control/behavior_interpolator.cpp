#include "control/behavior_interpolator.h"

#include <algorithm>

namespace ebba::control {

BehaviorInterpolator::BehaviorInterpolator(const Behavior& initial, double blend_time_s)
    : from_(initial), target_(initial), current_(initial), blend_time_(blend_time_s) {}

void BehaviorInterpolator::setTarget(const Behavior& target) {
  if (target == target_) return;
  from_ = current_;
  target_ = target;
  progress_ = blend_time_ > 0.0 ? 0.0 : 1.0;
  if (progress_ >= 1.0) current_ = target_;
  ++revision_;
}

void BehaviorInterpolator::reset(const Behavior& b) {
  from_ = target_ = current_ = b;
  progress_ = 1.0;
  ++revision_;
}

const Behavior& BehaviorInterpolator::update(double dt) {
  if (progress_ >= 1.0) return current_;
  progress_ = std::min(1.0, progress_ + dt / blend_time_);
  // Linear blend in every parameter: the CPG modules time their own changes on top of it.
  for (int i = 0; i < kBehaviorSize; ++i) {
    current_[i] = from_[i] + (target_[i] - from_[i]) * progress_;
  }
  if (progress_ >= 1.0) current_ = target_;
  return current_;
}

}  // namespace ebba::control
