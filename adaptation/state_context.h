// State context estimation (thesis 3.5): the four context features z of eq. 3.17 from an
// elevation map of the region of interest, and the sliding-window smoother of section 5.3.
#pragma once

#include <Eigen/Core>
#include <deque>

#include "adaptation/features.h"
#include "core/elevation_grid.h"

namespace ebba::adaptation {

// The four context features in the storage units of features.h. NaN marks a feature the map
// gave no data for (e.g. obstacle_height of a single patch).
struct ContextValues {
  double slope_x = 0.0;          // deg, positive: terrain rising ahead
  double slope_y = 0.0;          // deg, positive: terrain rising to the left
  double obstacle_height = 0.0;  // m, Algorithm 1 (sign kept, positive preferred)
  double roughness = 0.0;        // % of the robot's maximum step height

  Context toArray() const { return {slope_x, slope_y, obstacle_height, roughness}; }
  static ContextValues fromArray(const Context& z) { return {z[0], z[1], z[2], z[3]}; }
};

// The frame Algorithm 1 compares heights in. The thesis transforms the ROI "to the robot's
// coordinate system making the step hazard independent from the ground inclination".
enum class ObstacleFrame {
  Plane,    // distances to the least-squares plane: the frame of a body parallel to the ground
  Robot,    // the robot frame given by robot_tilt (IMU roll and pitch)
  Gravity,  // raw heights along gravity (a ramp's patch-to-patch rise counts as a step)
};

struct ContextOptions {
  double min_diff = 0.02;         // m: Algorithm 1 ignores smaller patch differences
  double max_step_height = 0.2;   // m: the robot's maximum step height (roughness in %)
  double motion_direction = 0.0;  // rad in the heading frame (0 forward, pi/2 left)
  ObstacleFrame obstacle_frame = ObstacleFrame::Plane;
  // Robot frame -> heading frame (roll and pitch only), for ObstacleFrame::Robot.
  Eigen::Matrix3d robot_tilt = Eigen::Matrix3d::Identity();
};

// The whole map is the region of interest (the caller samples the ROI: beneath the robot for an
// experience, ahead of it for the configurator). Unknown (NaN) patches are skipped. An invalid
// map (see ElevationGrid::valid) gives NaN for every feature.
//  slope_x, slope_y: least-squares plane z = a x + b y + c over the patch centres (Gu et al.
//    2008); the angles of the plane's normal to gravity in the x-z and y-z planes of the
//    heading frame, atan(a) and atan(b), in degrees.
//  obstacle_height: Algorithm 1 verbatim over every patch and its neighbour in the motion
//    direction (the 8-neighbour nearest to motion_direction), heights in obstacle_frame.
//  roughness: standard deviation of the patches' distances to the plane along its normal,
//    in percent of max_step_height (Table 5.1: 0-100 %).
ContextValues estimateContext(const ElevationGrid& map, const ContextOptions& options = {});

// Algorithm 1 alone, on heights already in the comparison frame (row-major like the map):
// exposed for tests and for callers with their own frame transform.
double obstacleHeight(const ElevationGrid& map_in_frame, double min_diff, double motion_direction);

// Sliding-window average of the context over the last window_s seconds by time stamps (thesis
// 5.3: "a sliding window average filter over all values of the last 1 s"), per feature over its
// finite values.
class ContextSmoother {
 public:
  explicit ContextSmoother(double window_s = 1.0) : window_s_(window_s) {}

  // Adds a sample and returns the average over the samples with time > time_s - window_s.
  // A time stamp earlier than the last one (a reset of the simulation) restarts the window.
  ContextValues add(double time_s, const ContextValues& z);
  ContextValues value() const;
  size_t size() const { return samples_.size(); }
  double window() const { return window_s_; }
  void reset() { samples_.clear(); }

 private:
  struct Sample {
    double time_s;
    Context z;
  };
  double window_s_;
  std::deque<Sample> samples_;
};

}  // namespace ebba::adaptation
