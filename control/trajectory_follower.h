// TrajectoryFollower (thesis 5.3.1): follows a polyline path with a target point 0.5 m ahead of
// the closest path point; velocity_x from 0 to a maximum, lower for a larger heading error;
// velocity_rot within +-10 deg/s; velocity_y 0.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "control/velocity_helper.h"

namespace ebba::control {

struct FollowerOptions {
  double lookahead_m = 0.5;
  double max_velocity_x = 0.1;         // m/s
  double max_velocity_rot_deg = 10.0;  // deg/s
  double heading_gain = 0.5;           // 1/s: velocity_rot per rad of heading error
  double stop_heading_deg = 60.0;      // velocity_x reaches 0 at this heading error
  double goal_tolerance_m = 0.15;      // done within this distance of the path end
};

// `v` on the grid of equal steps of at most `step` from -limit to limit (limit on the grid, so
// that the follower's top speed is commanded as it is: 0.15 m/s on a grid of 0.02 m/s steps
// would round to 0.14 below it and to 0.16 past it), clamped to [-limit, limit]. A limit that
// is a multiple of `step` keeps that grid. step <= 0: v clamped only.
double quantizeToLimit(double v, double step, double limit);

struct PathProgress {
  double s = 0.0;         // arc length of the closest point (m)
  double distance = 0.0;  // lateral distance to the path (m)
  Eigen::Vector2d closest = Eigen::Vector2d::Zero();
  double heading = 0.0;  // path direction at the closest point (rad)
};

class TrajectoryFollower {
 public:
  TrajectoryFollower(std::vector<Eigen::Vector2d> path, const FollowerOptions& options = {});

  // The command for the robot at (x, y) with heading yaw (rad).
  VelocityCommand command(const Eigen::Vector2d& position, double yaw);
  bool done() const { return done_; }
  double length() const { return total_; }
  // Closest point on the path (searches the whole path; monotone progress is not required).
  PathProgress project(const Eigen::Vector2d& p) const;
  Eigen::Vector2d pointAt(double s) const;
  double headingAt(double s) const;
  const FollowerOptions& options() const { return options_; }
  // How long the user keeps each command before it takes a new one (s; a zero-order hold, e.g.
  // until the behavior interpolator has blended the last one in). The heading loop through such
  // a hold overshoots for heading_gain * hold > 1 and oscillates with growing amplitude (up to
  // the rate limit) beyond 2, so the gain is lowered to 1 / hold where needed. 0: no hold.
  void setCommandHold(double seconds) { hold_s_ = seconds; }
  double effectiveHeadingGain() const;

 private:
  std::vector<Eigen::Vector2d> path_;
  std::vector<double> cum_;  // arc length at each vertex
  double total_ = 0.0;
  FollowerOptions options_;
  bool done_ = false;
  double progress_ = 0.0;  // furthest arc length reached, to avoid jumping back at crossings
  double hold_s_ = 0.0;
};

}  // namespace ebba::control
