#include "control/trajectory_follower.h"
#include "core/units.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ebba::control {

namespace {
double wrap(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}
}  // namespace

TrajectoryFollower::TrajectoryFollower(std::vector<Eigen::Vector2d> path,
                                       const FollowerOptions& options)
    : path_(std::move(path)), options_(options) {
  if (path_.size() < 2) throw std::invalid_argument("TrajectoryFollower: path needs 2 points");
  cum_.push_back(0.0);
  for (size_t i = 1; i < path_.size(); ++i) {
    total_ += (path_[i] - path_[i - 1]).norm();
    cum_.push_back(total_);
  }
}

PathProgress TrajectoryFollower::project(const Eigen::Vector2d& p) const {
  PathProgress best;
  best.distance = 1e300;
  for (size_t i = 0; i + 1 < path_.size(); ++i) {
    const Eigen::Vector2d a = path_[i], d = path_[i + 1] - path_[i];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d c = a + t * d;
    const double dist = (p - c).norm();
    if (dist < best.distance) {
      best.distance = dist;
      best.closest = c;
      best.s = cum_[i] + t * std::sqrt(len2);
      best.heading = std::atan2(d.y(), d.x());
    }
  }
  return best;
}

Eigen::Vector2d TrajectoryFollower::pointAt(double s) const {
  s = std::clamp(s, 0.0, total_);
  for (size_t i = 0; i + 1 < path_.size(); ++i) {
    if (s <= cum_[i + 1] || i + 2 == path_.size()) {
      const double len = cum_[i + 1] - cum_[i];
      const double t = len > 0.0 ? (s - cum_[i]) / len : 0.0;
      return path_[i] + t * (path_[i + 1] - path_[i]);
    }
  }
  return path_.back();
}

double TrajectoryFollower::headingAt(double s) const {
  s = std::clamp(s, 0.0, total_);
  for (size_t i = 0; i + 1 < path_.size(); ++i) {
    if (s <= cum_[i + 1] || i + 2 == path_.size()) {
      const Eigen::Vector2d d = path_[i + 1] - path_[i];
      return std::atan2(d.y(), d.x());
    }
  }
  return 0.0;
}

double quantizeToLimit(double v, double step, double limit) {
  if (!(step > 0.0) || !(limit > 0.0)) return std::clamp(v, -std::fabs(limit), std::fabs(limit));
  // The fewest steps of at most `step` that reach the limit (1e-9: a limit that is a multiple of
  // the step up to rounding keeps it).
  const double n = std::max(1.0, std::ceil(limit / step - 1e-9));
  const double q = limit / n;
  return std::clamp(std::round(v / q) * q, -limit, limit);
}

double TrajectoryFollower::effectiveHeadingGain() const {
  return hold_s_ > 0.0 ? std::min(options_.heading_gain, 1.0 / hold_s_) : options_.heading_gain;
}

VelocityCommand TrajectoryFollower::command(const Eigen::Vector2d& position, double yaw) {
  VelocityCommand cmd;
  const PathProgress pr = project(position);
  progress_ = std::max(progress_, pr.s);
  if ((position - path_.back()).norm() < options_.goal_tolerance_m || progress_ >= total_ - 1e-6) {
    done_ = true;
  }
  if (done_) return cmd;
  // The target point lies lookahead metres further along the path than the closest point.
  const Eigen::Vector2d target = pointAt(pr.s + options_.lookahead_m);
  const Eigen::Vector2d d = target - position;
  const double err = wrap(std::atan2(d.y(), d.x()) - yaw);
  const double maxRot = deg2rad(options_.max_velocity_rot_deg);
  cmd.vrot = std::clamp(effectiveHeadingGain() * err, -maxRot, maxRot);
  const double stop = deg2rad(options_.stop_heading_deg);
  cmd.vx = options_.max_velocity_x * std::clamp(1.0 - std::fabs(err) / stop, 0.0, 1.0);
  cmd.vy = 0.0;
  return cmd;
}

}  // namespace ebba::control
