// Contact odometry with the IMU (the robot's own pose for the sensed map) on a synthetic walk
// whose truth is known: six feet fixed on the ground in two alternating tripods, the body
// translating and turning, tilted like a robot on a cross slope.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "adaptation/leg_odometry.h"

namespace ebba::adaptation {
namespace {

struct Walk {
  Eigen::Vector3d v{0.1, 0.02, 0.0};  // m/s, world
  double omega = 0.05;                // rad/s about gravity
  double roll = 0.15, pitch = -0.1;   // rad, constant tilt
  double gyro_sigma = 0.0;            // rad/s white noise on each gyro axis
  double dt = 0.01;

  Eigen::Matrix3d rotation(double t) const {
    return (Eigen::AngleAxisd(omega * t, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
  Eigen::Vector3d position(double t) const { return Eigen::Vector3d(1.0, -2.0, 0.3) + v * t; }
};

// Runs the walk for `seconds`: each tripod stands for 1 s while the other swings (and is
// placed again under the hip when it lands); returns the odometry.
LegOdometry run(const Walk& w, double seconds, uint64_t seed = 1) {
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.linear() = w.rotation(0.0);
  start.translation() = w.position(0.0);
  LegOdometry odo(start);
  const std::vector<Eigen::Vector3d> hips = {{0.3, 0.2, 0},  {0.0, 0.25, 0},  {-0.3, 0.2, 0},
                                             {0.3, -0.2, 0}, {0.0, -0.25, 0}, {-0.3, -0.2, 0}};
  std::vector<Eigen::Vector3d> feet_world(6);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto place = [&](size_t l, double t) {
    feet_world[l] = w.position(t) + w.rotation(t) * (hips[l] + Eigen::Vector3d(0, 0, -0.3));
  };
  for (size_t l = 0; l < 6; ++l) place(l, 0.0);
  EvaluationSample s;
  s.dt = w.dt;
  s.foot_pos.resize(6);
  s.contact.resize(6);
  int last_phase = 0;
  const long long steps = std::llround(seconds / w.dt);
  for (long long k = 0; k <= steps; ++k) {
    const double t = k * w.dt;
    const int phase = static_cast<int>(std::floor(t)) % 2;  // tripod 0 (legs 0, 2, 4) or 1
    if (phase != last_phase) {
      // The tripod that swung lands under its hips.
      for (size_t l = 0; l < 6; ++l) {
        if (static_cast<int>(l % 2) != last_phase) place(l, t);
      }
      last_phase = phase;
    }
    const Eigen::Matrix3d r = w.rotation(t);
    for (size_t l = 0; l < 6; ++l) {
      // The swinging tripod is off the ground; its kinematic position is irrelevant.
      s.contact[l] = static_cast<int>(l % 2) == phase || (t - std::floor(t)) < 0.05;
      s.foot_pos[l] = r.transpose() * (feet_world[l] - w.position(t));
    }
    s.orientation = Eigen::Quaterniond(r);
    s.gyro = r.transpose() * Eigen::Vector3d(0, 0, w.omega);
    if (w.gyro_sigma > 0) {
      s.gyro += w.gyro_sigma * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    }
    s.time_s = t;
    odo.update(s);
  }
  return odo;
}

TEST(LegOdometry, ExactSensorsTrackATiltedTurningWalk) {
  Walk w;
  const double T = 20.0;
  const LegOdometry odo = run(w, T);
  const Eigen::Vector3d truth = w.position(T);
  // The heading integrates omega with the rectangle rule: exact for a constant rate.
  EXPECT_NEAR(odo.yaw(), w.omega * T, 1e-9);
  EXPECT_LT((odo.pose().translation() - truth).norm(), 1e-6)
      << odo.pose().translation().transpose() << " vs " << truth.transpose();
  EXPECT_TRUE(odo.pose().linear().isApprox(w.rotation(T), 1e-9));
  EXPECT_NEAR(odo.distance(), w.v.head<2>().norm() * T, 1e-6);
  EXPECT_EQ(odo.periodsWithoutSupport(), 0);
}

TEST(LegOdometry, GyroNoiseMakesTheHeadingDriftLikeARandomWalk) {
  Walk w;
  w.gyro_sigma = 0.01;
  const double T = 100.0;
  // Heading error after T: sigma sqrt(dt T) = 0.01 rad for each seed; over 8 seeds the errors
  // are neither zero nor beyond 4 standard deviations, and the position drifts with them.
  double sum2 = 0.0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const LegOdometry odo = run(w, T, seed);
    const double e = odo.yaw() - w.omega * T;
    EXPECT_LT(std::abs(e), 0.04) << seed;
    sum2 += e * e;
  }
  const double rms = std::sqrt(sum2 / 8);
  EXPECT_GT(rms, 0.003);
  EXPECT_LT(rms, 0.02);
}

TEST(LegOdometry, NoSupportHoldsThePositionAndIsCounted) {
  LegOdometry odo;
  EvaluationSample s;
  s.foot_pos = {{0.3, 0.2, -0.3}, {-0.3, -0.2, -0.3}};
  s.contact = {false, false};
  odo.update(s);
  s.foot_pos[0].x() -= 0.05;  // would be a step forward, but nothing stands
  odo.update(s);
  EXPECT_EQ(odo.periodsWithoutSupport(), 1);
  EXPECT_TRUE(odo.pose().translation().isZero());
  // One foot standing through both periods moves the base by its kinematic shift.
  s.contact = {true, false};
  odo.update(s);
  s.foot_pos[0].x() -= 0.05;
  odo.update(s);
  EXPECT_NEAR(odo.pose().translation().x(), 0.05, 1e-12);
}

}  // namespace
}  // namespace ebba::adaptation
