// State context estimation (thesis 3.5): slopes, Algorithm 1, roughness and the 1 s smoother on
// synthetic elevation maps whose features are known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include <Eigen/Geometry>

#include "adaptation/state_context.h"

namespace ebba::adaptation {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A 20 x 20 map of 8 cm patches (1.6 m square) with heights h(x, y) in the heading frame.
ElevationGrid makeMap(const std::function<double(double, double)>& h, int rows = 20,
                      int cols = 20) {
  ElevationGrid m;
  m.rows = rows;
  m.cols = cols;
  m.patch = 0.08;
  m.origin = {3.0, -1.0};
  m.yaw = 0.4;  // the world pose does not matter: everything is in the heading frame
  m.heights.resize(static_cast<size_t>(rows * cols));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Eigen::Vector2d p = m.localCentre(r, c);
      m.at(r, c) = h(p.x(), p.y());
    }
  }
  return m;
}

TEST(StateContext, FlatGroundIsZero) {
  const ContextValues z = estimateContext(makeMap([](double, double) { return 0.3; }));
  EXPECT_NEAR(z.slope_x, 0.0, 1e-9);
  EXPECT_NEAR(z.slope_y, 0.0, 1e-9);
  EXPECT_NEAR(z.obstacle_height, 0.0, 1e-12);
  EXPECT_NEAR(z.roughness, 0.0, 1e-6);
}

TEST(StateContext, RampAheadGivesSlopeX) {
  const double t = std::tan(15.0 * kDeg);
  const ElevationGrid m = makeMap([t](double x, double) { return 0.5 + t * x; });
  const ContextValues z = estimateContext(m);
  EXPECT_NEAR(z.slope_x, 15.0, 1.5);
  EXPECT_NEAR(z.slope_x, 15.0, 1e-6);  // exact for an exact plane
  EXPECT_NEAR(z.slope_y, 0.0, 1e-6);
  EXPECT_NEAR(z.roughness, 0.0, 1e-6);
  // Relative to the ground plane (the robot walks parallel to it) a ramp has no step ...
  EXPECT_NEAR(z.obstacle_height, 0.0, 1e-9);
  // ... while raw heights rise by 8 cm * tan 15 = 2.1 cm per patch, above min_diff.
  ContextOptions raw;
  raw.obstacle_frame = ObstacleFrame::Gravity;
  EXPECT_NEAR(estimateContext(m, raw).obstacle_height, 0.08 * t, 1e-9);
  // In the frame of a robot pitched nose-up with the ramp the step vanishes as well.
  ContextOptions robot;
  robot.obstacle_frame = ObstacleFrame::Robot;
  robot.robot_tilt = Eigen::AngleAxisd(-15.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(estimateContext(m, robot).obstacle_height, 0.0, 1e-9);
  // Downhill ahead is a negative slope.
  EXPECT_NEAR(estimateContext(makeMap([t](double x, double) { return -t * x; })).slope_x, -15.0,
              1e-6);
}

TEST(StateContext, SidewaysRampGivesSlopeYWithItsSign) {
  const double t = std::tan(10.0 * kDeg);
  const ContextValues left = estimateContext(makeMap([t](double, double y) { return t * y; }));
  EXPECT_NEAR(left.slope_y, 10.0, 1.5);  // rising to the left (+y) is positive
  EXPECT_NEAR(left.slope_x, 0.0, 1e-6);
  const ContextValues right = estimateContext(makeMap([t](double, double y) { return -t * y; }));
  EXPECT_NEAR(right.slope_y, -10.0, 1.5);
  EXPECT_LT(right.slope_y, 0.0);
}

TEST(StateContext, StepAheadGivesObstacleHeight) {
  // A 0.1 m step 0.2 m ahead of the map centre.
  const ElevationGrid up = makeMap([](double x, double) { return x > 0.2 ? 0.1 : 0.0; });
  const ContextValues z = estimateContext(up);
  EXPECT_NEAR(z.obstacle_height, 0.1, 0.02);
  EXPECT_GT(z.slope_x, 0.0);  // the plane through a step leans towards it
  ContextOptions raw;
  raw.obstacle_frame = ObstacleFrame::Gravity;
  EXPECT_NEAR(estimateContext(up, raw).obstacle_height, 0.1, 1e-12);
  // Going down the same step keeps the sign.
  const ElevationGrid down = makeMap([](double x, double) { return x > 0.2 ? -0.1 : 0.0; });
  EXPECT_NEAR(estimateContext(down, raw).obstacle_height, -0.1, 1e-12);
  EXPECT_NEAR(estimateContext(down).obstacle_height, -0.1, 0.02);
  // A step to the side is no obstacle for walking forward, but is for walking left.
  const ElevationGrid side = makeMap([](double, double y) { return y > 0.1 ? 0.1 : 0.0; });
  EXPECT_NEAR(estimateContext(side, raw).obstacle_height, 0.0, 1e-12);
  raw.motion_direction = M_PI / 2;
  EXPECT_NEAR(estimateContext(side, raw).obstacle_height, 0.1, 1e-12);
  raw.motion_direction = -M_PI / 2;  // walking right: the same edge is a step down
  EXPECT_NEAR(estimateContext(side, raw).obstacle_height, -0.1, 1e-12);
}

// Algorithm 1 compares each patch with its neighbour in the direction of motion (thesis 3.5):
// walking backwards the robot sees the step behind it, walking sideways the one beside it, and a
// diagonal motion takes the diagonal neighbour nearest to it.
TEST(StateContext, ObstacleHeightIsTakenInTheDirectionOfMotion) {
  ContextOptions o;
  o.obstacle_frame = ObstacleFrame::Gravity;
  // A 0.1 m platform behind the robot (x < -0.2): ahead it is a step down, behind a step up.
  const ElevationGrid behind = makeMap([](double x, double) { return x < -0.2 ? 0.1 : 0.0; });
  o.motion_direction = 0.0;
  EXPECT_NEAR(estimateContext(behind, o).obstacle_height, -0.1, 1e-12);
  o.motion_direction = M_PI;
  EXPECT_NEAR(estimateContext(behind, o).obstacle_height, 0.1, 1e-12);
  o.motion_direction = -M_PI;  // the same direction
  EXPECT_NEAR(estimateContext(behind, o).obstacle_height, 0.1, 1e-12);
  // A platform to the right (y < -0.1): walking right climbs it, walking left leaves it.
  const ElevationGrid right = makeMap([](double, double y) { return y < -0.1 ? 0.08 : 0.0; });
  o.motion_direction = -M_PI / 2;
  EXPECT_NEAR(estimateContext(right, o).obstacle_height, 0.08, 1e-12);
  o.motion_direction = M_PI / 2;
  EXPECT_NEAR(estimateContext(right, o).obstacle_height, -0.08, 1e-12);
  o.motion_direction = 0.0;
  EXPECT_NEAR(estimateContext(right, o).obstacle_height, 0.0, 1e-12);
  // Moving at 25 deg (nearer 45 than 0) the neighbour is the diagonal one, which crosses a
  // platform on the left; the straight-ahead neighbour would not.
  const ElevationGrid left = makeMap([](double, double y) { return y > 0.1 ? 0.05 : 0.0; });
  EXPECT_NEAR(obstacleHeight(left, 0.02, 25.0 * kDeg), 0.05, 1e-12);
  EXPECT_NEAR(obstacleHeight(left, 0.02, 20.0 * kDeg), 0.0, 1e-12);
  EXPECT_NEAR(obstacleHeight(left, 0.02, 160.0 * kDeg), 0.0, 1e-12);
  EXPECT_NEAR(obstacleHeight(left, 0.02, 155.0 * kDeg), 0.05, 1e-12);
}

TEST(StateContext, AlgorithmOnePrefersPositiveSteps) {
  // One row along x: down 0.15 m, then up 0.03 m (a pit): the positive step wins although it is
  // smaller, and a difference below min_diff counts as none.
  ElevationGrid m;
  m.rows = 5;
  m.cols = 1;
  m.heights = {0.0, -0.15, -0.15, -0.12, -0.11};
  EXPECT_NEAR(obstacleHeight(m, 0.02, 0.0), 0.03, 1e-12);
  EXPECT_NEAR(obstacleHeight(m, 0.05, 0.0), -0.15, 1e-12);  // 0.03 is now below min_diff
  EXPECT_NEAR(obstacleHeight(m, 0.2, 0.0), 0.0, 1e-12);
  m.heights = {0.0, 0.05, -0.2, -0.2, -0.2};  // up first, then a larger drop: still positive
  EXPECT_NEAR(obstacleHeight(m, 0.02, 0.0), 0.05, 1e-12);
  m.heights = {0.0, std::nan(""), 0.3, 0.3, 0.3};  // unknown patches are skipped
  EXPECT_NEAR(obstacleHeight(m, 0.02, 0.0), 0.0, 1e-12);
  m.rows = 1;  // a single patch has no neighbour
  m.heights = {0.0};
  EXPECT_TRUE(std::isnan(obstacleHeight(m, 0.02, 0.0)));
}

TEST(StateContext, RoughFieldIsRougherThanFlat) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  ElevationGrid m = makeMap([&](double x, double) { return 0.05 * x; });
  for (double& h : m.heights) h += u(rng);
  ContextOptions o;
  o.max_step_height = 0.2;
  const ContextValues z = estimateContext(m, o);
  // Uniform noise of +-3 cm has a standard deviation of 3 cm / sqrt(3) = 8.7 % of 0.2 m.
  EXPECT_NEAR(z.roughness, 100.0 * 0.03 / std::sqrt(3.0) / 0.2, 1.5);
  EXPECT_GT(z.roughness, estimateContext(makeMap([](double, double) { return 0.0; })).roughness);
  EXPECT_NEAR(z.slope_x, std::atan(0.05) / kDeg, 0.5);
  // The normalization follows the robot: a smaller robot finds the same field rougher.
  o.max_step_height = 0.1;
  EXPECT_NEAR(estimateContext(m, o).roughness, 2.0 * z.roughness, 1e-9);
}

TEST(StateContext, UnknownPatchesAndInvalidMaps) {
  const double t = std::tan(15.0 * kDeg);
  ElevationGrid m = makeMap([t](double x, double) { return t * x; });
  for (int r = 0; r < m.rows; r += 3) m.at(r, r) = std::nan("");
  EXPECT_NEAR(estimateContext(m).slope_x, 15.0, 1e-6);
  ElevationGrid bad = m;
  bad.heights.pop_back();
  const ContextValues z = estimateContext(bad);
  EXPECT_TRUE(std::isnan(z.slope_x) && std::isnan(z.roughness) && std::isnan(z.obstacle_height));
  // One row along x still gives slope_x; its slope_y is 0, not arbitrary.
  const ContextValues row =
      estimateContext(makeMap([t](double x, double) { return t * x; }, 20, 1));
  EXPECT_NEAR(row.slope_x, 15.0, 1e-6);
  EXPECT_NEAR(row.slope_y, 0.0, 1e-9);
}

TEST(ContextSmoother, AveragesOverTheLastSecond) {
  ContextSmoother s;  // 1 s
  for (int k = 0; k < 300; ++k) {
    const double t = 0.01 * k;
    const double v = t < 2.0 ? 0.0 : 10.0;
    s.add(t, {v, -v, std::nan(""), 1.0});
  }
  // At t = 2.99 the window (1.99, 2.99] holds the 100 samples 2.00 .. 2.99, none of the zeros.
  const ContextValues z = s.value();
  EXPECT_EQ(s.size(), 100u);
  EXPECT_NEAR(z.slope_x, 10.0, 1e-9);
  EXPECT_NEAR(z.slope_y, -10.0, 1e-9);
  EXPECT_TRUE(std::isnan(z.obstacle_height));  // no finite sample
  EXPECT_NEAR(z.roughness, 1.0, 1e-12);
  // Half a second into a change the average is halfway.
  ContextSmoother h(1.0);
  ContextValues last;
  for (int k = 0; k <= 150; ++k) {
    const double t = 0.01 * k;
    last = h.add(t, {t < 1.0 - 1e-9 ? 0.0 : 4.0, 0, 0, 0});
  }
  EXPECT_NEAR(last.slope_x, 4.0 * 51.0 / 100.0, 1e-9);  // samples 0.51 .. 1.50: 51 of 100 at 4
  // A time stamp going backwards (a reset) restarts the window.
  EXPECT_NEAR(h.add(0.0, {7, 0, 0, 0}).slope_x, 7.0, 1e-12);
  EXPECT_EQ(h.size(), 1u);
}

}  // namespace
}  // namespace ebba::adaptation
