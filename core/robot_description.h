// RobotDescription: a robot as read from its folder (URDF for links, joints, masses, shapes and
// limits; robot.yaml for what URDF cannot say: legs, stand pose, servo, power, sensor noise).
// Plain data shared by the simulator (dynamics) and the control (kinematics).
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/yaml_reader.h"

namespace ebba {

enum class CollisionKind { Box, Sphere, Cylinder, Capsule };

struct CollisionSpec {
  CollisionKind kind = CollisionKind::Box;
  // Box: full extents. Sphere: radius in x. Cylinder/Capsule: radius in x, length in y (along
  // the local z axis, as in URDF; a capsule's length excludes the two half-spheres).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  Eigen::Vector4f rgba{0.6f, 0.6f, 0.65f, 1.0f};             // from the URDF visual, if any
};

struct LinkSpec {
  std::string name;
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the COM, link-frame axes
  std::vector<CollisionSpec> collisions;
  int parent_joint = -1;  // -1 for the root link
  std::vector<int> child_joints;
};

enum class JointKind { Revolute, Continuous, Fixed };

struct JointSpec {
  std::string name;
  JointKind kind = JointKind::Fixed;
  int parent_link = -1, child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child frame in parent frame at q=0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // unit, in the joint (child) frame
  double lower = 0.0, upper = 0.0;                           // rad (Continuous: unbounded)
  double effort = 0.0;                                       // N m
  double velocity = 0.0;                                     // rad/s
  double damping = 0.0;                                      // N m s / rad
  double friction = 0.0;                                     // N m
  bool actuated() const { return kind != JointKind::Fixed; }
};

struct LegSpec {
  std::string name;
  std::vector<int> joints;  // joint indices from the body to the foot
  int foot_link = -1;
};

struct ServoSpec {
  double position_gain = 40.0;  // 1/s: commanded velocity = gain * position error
};

struct PowerSpec {
  double electronics_w = 0.0;          // constant baseline (W)
  double copper_loss_w_per_nm2 = 0.0;  // copper losses per joint: coefficient * torque^2
};

struct SensorNoiseSpec {  // standard deviations of additive Gaussian noise
  double joint_position_rad = 0.0;
  double joint_velocity_rad_s = 0.0;
  double joint_torque_nm = 0.0;
  double foot_force_n = 0.0;
  double imu_orientation_deg = 0.0;
  double imu_gyro_rad_s = 0.0;
  double imu_accel_m_s2 = 0.0;
};

// Contact of a robot geometry with the terrain: friction and the normal softness as a
// spring-damper (the simulation turns it into ERP and CFM for its step). The defaults give
// ERP 0.2 and CFM 1e-5 at a 1 ms step.
struct ContactSpec {
  double mu = 1.0;
  double stiffness = 2e7;  // N/m
  double damping = 8e4;    // N s/m
};

struct RobotDescription {
  std::string name, description;
  std::string dir, yaml_file, urdf_file;
  std::vector<LinkSpec> links;
  std::vector<JointSpec> joints;
  int base_link = -1;
  std::vector<LegSpec> legs;
  std::vector<int> actuated;       // indices of actuated joints: the order of every joint vector
  std::vector<double> stand_pose;  // per actuated joint (rad)
  double stand_height = 0.0;       // body origin above ground in the stand pose (m)
  ServoSpec servo;
  PowerSpec power;
  SensorNoiseSpec noise;
  ContactSpec foot_contact, body_contact;
  double max_roll_deg = 50.0, max_pitch_deg = 50.0;
  // Sections read by higher layers (behavior schema, feature limits), kept as parsed YAML.
  std::map<std::string, YamlNode> extra;

  int findLink(const std::string& name) const;
  int findJoint(const std::string& name) const;
  int actuatedIndex(int joint) const;  // position of a joint in `actuated`, -1 if none
  double totalMass() const;
  // Link frames in the base frame for actuated joint angles q (size actuated.size()).
  std::vector<Eigen::Isometry3d> linkPoses(const std::vector<double>& q) const;
};

// Loads robot.yaml and its URDF from a robot folder. Throws InputError naming the file, the
// line or field, and the reason.
RobotDescription loadRobotDescription(const std::string& dir);

}  // namespace ebba
