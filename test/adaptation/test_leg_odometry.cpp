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
  bool imu = false;  // the IMU's delta velocity (else NaN: the robot has none)
  // Slip: every stance foot slides over the ground at this velocity (world), and one leg
  // (-1: none) slides at lone_slide on top.
  Eigen::Vector3d feet_slide = Eigen::Vector3d::Zero();
  double slide_from_s = 0.0;  // the slide of every foot starts here
  int lone_slider = -1;
  Eigen::Vector3d lone_slide = Eigen::Vector3d::Zero();
  LegOdometryOptions options;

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
  LegOdometry odo(start, w.options, w.v);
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
    if (k > 0) {
      for (size_t l = 0; l < 6; ++l) {
        if (static_cast<int>(l % 2) != phase) continue;  // only standing feet slide
        if (t > w.slide_from_s) feet_world[l] += w.feet_slide * w.dt;
        if (static_cast<int>(l) == w.lone_slider) feet_world[l] += w.lone_slide * w.dt;
      }
    }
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
    // The specific force integrated: the velocity change (none: v is constant) minus g t.
    s.delta_velocity =
        w.imu ? Eigen::Vector3d(Eigen::Vector3d(0, 0, 9.81) * t) : Eigen::Vector3d::Constant(NAN);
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

TEST(LegOdometry, TheImuAgreesWithTrueMotionAndNothingIsTakenForSlip) {
  Walk w;
  w.imu = true;
  const double T = 20.0;
  const LegOdometry odo = run(w, T);
  EXPECT_LT((odo.pose().translation() - w.position(T)).norm(), 1e-6);
  EXPECT_EQ(odo.slipPeriods(), 0);
  EXPECT_EQ(odo.feetRejected(), 0);
  // The velocity estimate is the walk's.
  EXPECT_LT((odo.velocity() - w.v).norm(), 1e-3) << odo.velocity().transpose();
}

TEST(LegOdometry, AFootSlidingAloneIsLeftOut) {
  Walk w;
  w.lone_slider = 0;  // in the tripod of legs 0, 2, 4
  w.lone_slide = {-0.6, 0.2, 0.0};
  const double T = 10.0;
  const LegOdometry odo = run(w, T);
  EXPECT_LT((odo.pose().translation() - w.position(T)).norm(), 1e-6);
  EXPECT_GT(odo.feetRejected(), 400);  // leg 0 stands half the time: about 500 periods
  // Believed, it would have moved the estimate by a third of its slide while its tripod stood.
  w.options.reject_slip = false;
  const LegOdometry naive = run(w, T);
  EXPECT_GT((naive.pose().translation() - w.position(T)).norm(), 0.3);
}

TEST(LegOdometry, EveryFootSlidingIsCaughtByTheImu) {
  // Striding in place against an obstacle: the body stands, and after 2 s of standing (the
  // robot at its start) every stance foot slides back.
  Walk w;
  w.v.setZero();
  w.omega = 0.0;
  w.feet_slide = {-0.1, 0.0, 0.0};
  w.slide_from_s = 2.0;
  const double T = 30.0;
  const LegOdometry blind = run(w, T);  // no IMU delta velocity: the feet are all there is
  EXPECT_NEAR((blind.pose().translation() - w.position(T)).norm(), 0.1 * (T - 2.0), 0.3);
  w.imu = true;
  const LegOdometry odo = run(w, T);
  // What the feet claimed until the slide was recognized (about 0.4 s) and its velocity then
  // decays (2 s): centimetres, against the blind estimate's metres.
  EXPECT_LT((odo.pose().translation() - w.position(T)).norm(), 0.15)
      << odo.pose().translation().transpose();
  EXPECT_GT(odo.slipPeriods(), 0.9 * (T - 2.0) / w.dt);
  EXPECT_LT(odo.velocity().norm(), 0.01);
}

TEST(LegOdometry, BadOptionsAreRefusedNamingTheField) {
  LegOdometryOptions o;
  o.slip_enter_m_s = 0.0;
  try {
    LegOdometry odo(Eigen::Isometry3d::Identity(), o);
    FAIL() << "accepted slip_enter_m_s = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slip_enter_m_s"), std::string::npos) << e.what();
  }
  o = {};
  o.velocity_time_constant_s = NAN;
  EXPECT_THROW(LegOdometry(Eigen::Isometry3d::Identity(), o), std::invalid_argument);
  o = {};
  o.slip_leave_m_s = 2.0 * o.slip_enter_m_s;  // no hysteresis the right way round
  EXPECT_THROW(LegOdometry(Eigen::Isometry3d::Identity(), o), std::invalid_argument);
}

}  // namespace
}  // namespace ebba::adaptation
