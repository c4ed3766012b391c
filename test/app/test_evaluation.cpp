// Self-evaluation and state context in the simulator (thesis 3.4, 3.5), and recording of
// experiences (4.2-4.4) through the CLI, including a SIGKILL in the middle.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "adaptation/knowledge_base.h"
#include "app/station/station.h"
#include "core/resources.h"

using namespace ebba;
using namespace ebba::app;
namespace fs = std::filesystem;

namespace {

std::string writeTrack(const std::string& name, const std::string& elements) {
  const fs::path p = fs::temp_directory_path() / (name + ".yaml");
  std::ofstream(p) << "name: " << name << "\nstart: {x: 0, y: 0, yaw_deg: 0}\n"
                   << "bounds: {x: [-5, 10], y: [-5, 5]}\npath: [[0, 0], [8, 0]]\n"
                   << "elements:\n"
                   << elements;
  return p.string();
}

// Stands the robot at (x, y) and runs the pipeline for a moment.
adaptation::ContextValues contextAt(const std::string& track, double x, double y, bool ahead) {
  Station st(loadScenario("hexapod", track));
  st.simulation().placeRobot(x, y, 0.0);
  st.run(1.2);
  return ahead ? st.evaluation().contextAhead() : st.evaluation().liveContext();
}

}  // namespace

TEST(Evaluation, StandingStill) {
  Station st(loadScenario("hexapod", "flat"));
  st.run(3.0);
  const auto& p = st.evaluation().livePerformance();
  EXPECT_NEAR(p.velocity_x, 0.0, 0.005);
  EXPECT_NEAR(p.velocity_y, 0.0, 0.005);
  EXPECT_NEAR(p.velocity_rot, 0.0, 0.5);
  // The stand pose's support hexagon (feet at x +-0.35, y +-0.41 and 0, +-0.45): the nearest
  // edge to the COM is front fl-fr at x = 0.35 (the COM is at the centre within millimetres).
  EXPECT_NEAR(p.ssm, 0.35, 0.005);
  EXPECT_GT(p.dsa, 0.0);
  EXPECT_GE(p.power, st.scenario().robot->power.electronics_w);
  EXPECT_NEAR(p.body_height, 0.22, 0.01);
  EXPECT_NEAR(p.body_width, 0.9, 0.01);
}

TEST(Evaluation, OdometryMatchesGroundTruthWhileWalking) {
  Station st(loadScenario("hexapod", "flat"));
  std::vector<adaptation::Experience> exps;
  st.addExperienceListener([&](Station&, const adaptation::Experience& e) { exps.push_back(e); });
  st.setVelocity({0.1, 0.0, 0.0});
  const double x0 = st.status().base.position.x();
  st.run(20.0);
  const double truth = (st.status().base.position.x() - x0) / 20.0;
  ASSERT_GE(exps.size(), 4u);
  const adaptation::Experience& e = exps.back();
  EXPECT_NEAR(e.p[0], truth, 0.1 * truth);  // velocity_x from contact odometry
  EXPECT_NEAR(e.p[3], 0.22, 0.01);          // body_height from forward kinematics
  EXPECT_NEAR(e.cycle_duration, 2.0, 0.02);
  EXPECT_EQ(e.b[control::Param::step_length_x],
            st.controller().appliedBehavior()[control::Param::step_length_x]);
  for (double z : e.z) EXPECT_NEAR(z, 0.0, 0.5);
}

TEST(Evaluation, VibrationOnASteppingFieldExceedsFlat) {
  auto meanVibration = [](const std::string& track) {
    Station st(loadScenario("hexapod", track));
    double sum = 0.0;
    int n = 0;
    st.addExperienceListener([&](Station&, const adaptation::Experience& e) {
      sum += e.p[9];
      ++n;
    });
    st.setVelocity({0.08, 0.0, 0.0});
    st.run(30.0);
    return n ? sum / n : -1.0;
  };
  const std::string field =
      std::string(EBBA_TEST_DATA_DIR) + "/../../app/data/tracks/stepping_field.yaml";
  EXPECT_GT(meanVibration(field), meanVibration("flat"));
}

TEST(Evaluation, TippingRobotHasNoPositiveMargin) {
  Station st(loadScenario("quadruped", "flat"));
  st.run(0.5);
  // Lift two legs on one side: the robot falls over to that side.
  std::vector<double> q = st.simulation().robot().jointTargets();
  bool sawNonPositive = false;
  for (int i = 0; i < 300; ++i) {
    const auto& kin = st.controller().kinematics();
    for (int leg : {0, 2}) {  // fl, rl
      Eigen::VectorXd ql = kin.legJoints(leg, q);
      ql(1) += (leg == 0 ? 1.0 : -1.0) * 0.01;  // swing them up
      kin.setLegJoints(leg, ql, q);
    }
    st.simulation().robot().setJointTargets(q);
    for (int k = 0; k < 10; ++k) st.simulation().step();
    // Evaluate directly from the sensors (the controller is bypassed here).
    adaptation::PerformanceEvaluator ev(*st.scenario().robot);
    adaptation::EvaluationSample s;
    const auto& r = st.simulation().robot().sensors();
    s.q = r.joint_position;
    s.dq = r.joint_velocity;
    s.tau = r.joint_torque;
    s.foot_force = r.foot_force;
    s.orientation = r.imu.orientation;
    s.gyro = r.imu.angular_velocity;
    s.accel = r.imu.linear_acceleration;
    adaptation::fillKinematics(kin, s);
    adaptation::fillContactFromForce(5.0, s);
    ev.add(s);
    if (i > 100 && ev.current().ssm <= 0.0) sawNonPositive = true;
  }
  EXPECT_TRUE(sawNonPositive);
}

TEST(Context, RampGivesSlopeX) {
  const auto z = contextAt("drc", 2.1, 0.0, false);  // on the 15 deg ramp
  EXPECT_NEAR(z.slope_x, 15.0, 1.5);
  EXPECT_NEAR(z.slope_y, 0.0, 1.5);
}

TEST(Context, SidewaysRampGivesSlopeYWithItsSign) {
  const std::string left = writeTrack(
      "ebba_side_ramp_left",
      "  - {type: ramp, start: [0, -1.5], yaw_deg: 90, angle_deg: 10, length: 3, width: 3}\n");
  EXPECT_NEAR(contextAt(left, 0.0, 0.0, false).slope_y, 10.0, 1.5);  // rising to the left
  const std::string right = writeTrack(
      "ebba_side_ramp_right",
      "  - {type: ramp, start: [0, 1.5], yaw_deg: -90, angle_deg: 10, length: 3, width: 3}\n");
  const auto z = contextAt(right, 0.0, 0.0, false);
  EXPECT_NEAR(z.slope_y, -10.0, 1.5);
  EXPECT_NEAR(z.slope_x, 0.0, 1.5);
}

TEST(Context, StepAheadGivesObstacleHeight) {
  const auto z = contextAt("drc", 4.6, 0.0, true);  // the 0.1 m step at x = 5 lies ahead
  EXPECT_NEAR(z.obstacle_height, 0.1, 0.02);
}

TEST(Context, FlatIsZeroAndRoughIsRougher) {
  const auto flat = contextAt("flat", 0.0, 0.0, false);
  EXPECT_NEAR(flat.slope_x, 0.0, 0.5);
  EXPECT_NEAR(flat.slope_y, 0.0, 0.5);
  EXPECT_NEAR(flat.obstacle_height, 0.0, 0.005);
  EXPECT_NEAR(flat.roughness, 0.0, 0.5);
  const std::string field =
      std::string(EBBA_TEST_DATA_DIR) + "/../../app/data/tracks/stepping_field.yaml";
  EXPECT_GT(contextAt(field, 2.6, 0.0, false).roughness, flat.roughness + 2.0);
}
