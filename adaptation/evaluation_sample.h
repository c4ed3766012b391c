// EvaluationSample: what the performance evaluation (thesis 3.4) reads every control period, from
// the robot's own sensors and its kinematic model only (never simulator ground truth).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "control/robot_kinematics.h"

namespace ebba::adaptation {

// Vectors are indexed like RobotDescription::actuated (joints) and RobotDescription::legs (feet).
// The caller keeps one sample and refills it every period, so the vectors keep their capacity.
struct EvaluationSample {
  double time_s = 0.0;
  double dt = 0.01;  // s since the previous sample (the control period t_period of eq. 3.15)

  std::vector<double> q, dq, tau;  // joint angle (rad), velocity (rad/s), torque (N m)

  std::vector<Eigen::Vector3d> foot_force;  // force of the ground on each foot, robot frame (N)
  std::vector<bool> contact;                // per leg: the foot supports the body
  // Foot sphere centres in the robot frame, forward kinematics of q (RobotKinematics).
  std::vector<Eigen::Vector3d> foot_pos;
  double foot_radius = 0.0;  // m; the contact point is the centre minus radius along gravity

  // IMU: orientation robot -> world (only its roll and pitch are trusted absolutely; yaw is used
  // as a difference between samples), gyro in the robot frame, specific force a - g in the robot
  // frame (reads +9.81 m/s^2 along world up at rest).
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2
  // The IMU's delta-velocity sum, world frame (sim::ImuReading::delta_velocity); NaN: the robot
  // reports none (the odometry then cannot tell slipping feet from motion).
  Eigen::Vector3d delta_velocity = Eigen::Vector3d::Constant(NAN);
  // The IMU's delta-angle sum, robot frame (sim::ImuReading::delta_angle); NaN: none (the gyro's
  // rate at the sample stands for the period).
  Eigen::Vector3d delta_angle = Eigen::Vector3d::Constant(NAN);

  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // centre of mass, robot frame (eq. 3.5)

  // Desired body rotational velocity phi_dot_body of eq. 3.16 (robot frame, rad/s), e.g. while
  // the posture controller changes body_rot_*; zero for a constant posture.
  Eigen::Vector3d desired_body_rate = Eigen::Vector3d::Zero();
};

// Fills foot_pos, foot_radius and com of `s` from s.q with the robot's kinematic model (the
// driver side of the evaluation: joint readings -> forward kinematics, eq. 3.5). s.q must have
// kin.dof() entries. Reuses the capacity of s.foot_pos.
void fillKinematics(const control::RobotKinematics& kin, EvaluationSample& s);

// Contact per leg from the measured foot forces: the component along world up (the force
// rotated by s.orientation) above `threshold_n`. Reuses the capacity of s.contact.
void fillContactFromForce(double threshold_n, EvaluationSample& s);

}  // namespace ebba::adaptation
