#include "adaptation/state_context.h"
#include "core/units.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace ebba::adaptation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = rad2deg(1.0);

struct Plane {
  bool ok = false;
  double a = 0.0, b = 0.0, c = 0.0;  // z = a (x - mx) + b (y - my) + c
  double mx = 0.0, my = 0.0;
  double at(const Eigen::Vector2d& p) const { return a * (p.x() - mx) + b * (p.y() - my) + c; }
  // Distance of (p, z) to the plane along its upward normal.
  double distance(const Eigen::Vector2d& p, double z) const {
    return (z - at(p)) / std::sqrt(1.0 + a * a + b * b);
  }
};

// Least-squares plane (Gu et al. 2008) through the known patch centres. Coordinates are centred
// on their mean, so a map of one row (or column) gets a = 0 (or b = 0) from the minimum-norm
// solution instead of an arbitrary tilt.
Plane fitPlane(const ElevationGrid& map) {
  Plane pl;
  int n = 0;
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      if (!std::isfinite(map.at(r, c))) continue;
      const Eigen::Vector2d p = map.localCentre(r, c);
      pl.mx += p.x();
      pl.my += p.y();
      ++n;
    }
  }
  if (n == 0) return pl;
  pl.mx /= n;
  pl.my /= n;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      const double z = map.at(r, c);
      if (!std::isfinite(z)) continue;
      const Eigen::Vector2d p = map.localCentre(r, c);
      const Eigen::Vector3d row(p.x() - pl.mx, p.y() - pl.my, 1.0);
      ata += row * row.transpose();
      atb += row * z;
    }
  }
  const Eigen::Vector3d sol = ata.completeOrthogonalDecomposition().solve(atb);
  pl.a = sol.x();
  pl.b = sol.y();
  pl.c = sol.z();
  pl.ok = sol.allFinite();
  return pl;
}

}  // namespace

double obstacleHeight(const ElevationGrid& map, double min_diff, double motion_direction) {
  // The neighbour in the motion direction (Algorithm 1, getNeighbor): of the 8 neighbours the
  // one whose direction is nearest, i.e. the motion direction rounded to a multiple of 45 deg.
  // Rows run along x, columns along y.
  const double octant = std::round(motion_direction / (M_PI / 4.0)) * (M_PI / 4.0);
  const int dr = static_cast<int>(std::lround(std::cos(octant)));
  const int dc = static_cast<int>(std::lround(std::sin(octant)));
  bool any = false;
  double obstacle_height = 0.0;  // Algorithm 1, line 1
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {   // line 2: for each patch in the ROI
      const int nr = r + dr, nc = c + dc;  // line 3: getNeighbor(patch, motion_direction)
      if (nr < 0 || nr >= map.rows || nc < 0 || nc >= map.cols) continue;
      const double h = map.at(r, c), hn = map.at(nr, nc);
      if (!std::isfinite(h) || !std::isfinite(hn)) continue;
      any = true;
      double diff = hn - h;                       // line 4
      if (std::abs(diff) < min_diff) diff = 0.0;  // lines 5-7
      if (diff > 0.0) {                           // lines 8-9: positive steps win
        obstacle_height = std::max(diff, obstacle_height);
      } else if (obstacle_height <= 0.0) {  // lines 10-13: negative only while no positive
        obstacle_height = std::min(diff, obstacle_height);
      }
    }
  }
  return any ? obstacle_height : kNaN;
}

ContextValues estimateContext(const ElevationGrid& map, const ContextOptions& options) {
  ContextValues z{kNaN, kNaN, kNaN, kNaN};
  if (!map.valid()) return z;
  const Plane plane = fitPlane(map);
  if (!plane.ok) return z;

  // Slopes: angles of the plane's normal (-a, -b, 1) to gravity in the x-z and y-z planes.
  z.slope_x = std::atan(plane.a) * kRadToDeg;
  z.slope_y = std::atan(plane.b) * kRadToDeg;

  // Roughness: standard deviation of the distances to the plane along its normal (their mean
  // is zero for a least-squares plane with intercept), normalized to the maximum step height.
  double sum2 = 0.0;
  int n = 0;
  ElevationGrid framed = map;  // heights in the comparison frame of Algorithm 1
  const Eigen::Matrix3d& t = options.robot_tilt;
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      const double h = map.at(r, c);
      if (!std::isfinite(h)) continue;
      const Eigen::Vector2d p = map.localCentre(r, c);
      const double d = plane.distance(p, h);
      sum2 += d * d;
      ++n;
      switch (options.obstacle_frame) {
        case ObstacleFrame::Plane:
          framed.at(r, c) = d;
          break;
        case ObstacleFrame::Robot:  // z of (x, y, h) in the robot frame: row 2 of tilt^T
          framed.at(r, c) = t(0, 2) * p.x() + t(1, 2) * p.y() + t(2, 2) * h;
          break;
        case ObstacleFrame::Gravity:
          break;
      }
    }
  }
  const double sigma = std::sqrt(sum2 / n);
  z.roughness = options.max_step_height > 0.0 ? 100.0 * sigma / options.max_step_height : kNaN;
  z.obstacle_height = obstacleHeight(framed, options.min_diff, options.motion_direction);
  return z;
}

ContextValues ContextSmoother::add(double time_s, const ContextValues& z) {
  if (!samples_.empty() && time_s < samples_.back().time_s) samples_.clear();
  samples_.push_back({time_s, z.toArray()});
  // The window is (t - window, t]; 1 ns of slack so that a sample exactly one window old is
  // dropped whatever the rounding of time stamps like 0.01 * k.
  const double oldest = time_s - window_s_ + 1e-9;
  while (!samples_.empty() && samples_.front().time_s < oldest) samples_.pop_front();
  return value();
}

ContextValues ContextSmoother::value() const {
  Context sum{}, out{};
  std::array<int, kContextSize> count{};
  for (const Sample& s : samples_) {
    for (int i = 0; i < kContextSize; ++i) {
      if (!std::isfinite(s.z[i])) continue;
      sum[i] += s.z[i];
      ++count[i];
    }
  }
  for (int i = 0; i < kContextSize; ++i) out[i] = count[i] > 0 ? sum[i] / count[i] : kNaN;
  return ContextValues::fromArray(out);
}

}  // namespace ebba::adaptation
