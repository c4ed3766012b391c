// BehaviorInterpolator: blends the applied behavior from the old to a new one over a blend
// time (thesis 4.3, 5.3: 2 s), so that a new behavior never jumps into the motion control.
#pragma once

#include "control/behavior.h"

namespace ebba::control {

class BehaviorInterpolator {
 public:
  explicit BehaviorInterpolator(const Behavior& initial, double blend_time_s = 2.0);

  // A new target; the blend starts from the currently applied (possibly half-blended) values.
  void setTarget(const Behavior& target);
  // Jumps to b at once (reset, tests).
  void reset(const Behavior& b);
  void setBlendTime(double s) { blend_time_ = s > 0.0 ? s : 0.0; }
  double blendTime() const { return blend_time_; }

  // Advances by dt and returns the applied behavior.
  const Behavior& update(double dt);
  const Behavior& current() const { return current_; }
  const Behavior& target() const { return target_; }
  bool blending() const { return progress_ < 1.0; }
  // Counts target changes: equal counts over a step cycle mean a constant commanded behavior.
  long long revision() const { return revision_; }

 private:
  Behavior from_, target_, current_;
  double blend_time_;
  double progress_ = 1.0;  // 0..1
  long long revision_ = 0;
};

}  // namespace ebba::control
