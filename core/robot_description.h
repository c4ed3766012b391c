// RobotDescription: a robot as read from its folder (URDF for links, joints, masses, shapes and
// limits; robot.yaml for what URDF cannot say: legs, stand pose, servo, power, scoring limits,
// sensor noise, range sensors).
// Plain data shared by the simulator (dynamics) and the control (kinematics).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/mesh_file.h"
#include "core/yaml_reader.h"

namespace ebba {

// Mesh: a triangle mesh from the URDF (STL, OBJ or PLY), simulated as an ODE trimesh or, by
// robot.yaml's `collision_meshes`, as its convex hull, or replaced by its bounding box at load
// time.
enum class CollisionKind { Box, Sphere, Cylinder, Capsule, Mesh };

// How mesh collisions are simulated (robot.yaml `collision_meshes`).
enum class MeshCollision {
  Trimesh,     // the triangles themselves (ODE trimesh; the most faithful and the dearest)
  ConvexHull,  // the convex hull of its vertices (ODE convex; feet and shells rarely differ)
  Box,         // the mesh's axis-aligned bounding box in its own frame (a fitted primitive)
};

struct CollisionSpec {
  CollisionKind kind = CollisionKind::Box;
  // Box: full extents. Sphere: radius in x. Cylinder/Capsule: radius in x, length in y (along
  // the local z axis, as in URDF; a capsule's length excludes the two half-spheres).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  Eigen::Vector4f rgba{0.6f, 0.6f, 0.65f, 1.0f};             // from the URDF visual, if any
  // Mesh: the triangles, scaled, in the collision frame (`origin`); size is their bounding
  // box's extents. Shared: copies of a description share the one mesh.
  std::shared_ptr<const TriangleMesh> mesh;
  std::string mesh_file;  // Mesh: the resolved file (for messages and the 3D view)
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  // Mesh: the URDF's scale (in `mesh`)
  bool convex = false;  // Mesh: `mesh` is the file's convex hull, simulated as an ODE convex
};

// What a link looks like in the 3D view (URDF <visual>); the simulator never reads it.
enum class VisualKind { Box, Sphere, Cylinder, Capsule, Mesh };

struct VisualSpec {
  VisualKind kind = VisualKind::Box;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();            // as CollisionSpec::size; Mesh: unused
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  std::optional<Eigen::Vector4f> rgba;                       // URDF material colour, if any
  std::string mesh_file;  // Mesh: absolute path, package:// and file:// resolved at load time
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
};

struct LinkSpec {
  std::string name;
  int line = 0;  // of its <link> element in the URDF, for error messages
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the COM, link-frame axes
  std::vector<CollisionSpec> collisions;
  std::vector<VisualSpec> visuals;
  int parent_joint = -1;  // -1 for the root link
  std::vector<int> child_joints;
};

enum class JointKind { Revolute, Continuous, Fixed };

struct JointSpec {
  std::string name;
  int line = 0;  // of its <joint> element in the URDF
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

// The stiffest velocity loop (N m s/rad) the warm start is measured stable with
// (docs/physics.md: at 100 N m s/rad the hexapod's power doubles, at 1e6 it fails).
inline constexpr double kWarmStartMaxServoDamping = 30.0;

// The solver settings a robot's simulation was measured at (robot.yaml `physics:`, the fidelity
// study of docs/physics.md). Each field given replaces sim::PhysicsParams' default for this robot
// (sim::robotPhysics); a command's PHYSICS options replace them in turn. A robot without the
// section simulates at the defaults, the setting every robot was first tuned at.
struct PhysicsSpec {
  std::optional<double> step_s;         // s, (0, 0.01]
  std::optional<int> iterations;        // quickstep sweeps, 1 .. 1000
  std::optional<std::string> stepper;   // "quickstep" or "exact"
  std::optional<double> servo_damping;  // N m s/rad, > 0
  std::optional<double> sor;            // (0, 2)
  std::optional<bool> warm_start;
  std::optional<std::string> sweep_order;  // "creation" or "trunk"
};

// One class of joint drive (brushless DC motor + harmonic drive + joint electronics), in the
// terms of its datasheets; the power model of eq. 3.14 evaluates it per joint (see
// adaptation/performance_evaluator.h).
struct DriveSpec {
  std::string name;
  double electronics_w = 0.0;             // per joint: joint controller, driver, sensors (W)
  double torque_constant_nm_per_a = 1.0;  // k_t of the motor
  double resistance_ohm = 0.0;            // terminal resistance R of the winding
  double gear_ratio = 1.0;                // N
  double gear_efficiency = 1.0;           // eta in (0, 1]
  double no_load_torque_nm = 0.0;  // at the motor shaft: motor and gear no-load running torque
  // Output torque per ampere of motor current, k_t N eta: I = tau / (k_t N eta).
  double outputTorquePerAmp() const {
    return torque_constant_nm_per_a * gear_ratio * gear_efficiency;
  }
};

struct PowerSpec {
  double electronics_w = 0.0;       // central electronics: computer, sensors, communication (W)
  std::vector<DriveSpec> drives;    // the drive classes
  std::vector<int> drive_of_joint;  // per actuated joint: index into drives, -1 for none
};

// What a run of this robot is scored against (thesis 5.3.1), each [value scoring 100 %, value
// scoring 0 %]: the energy a robot spends per metre is its own, not the track's.
struct RobotScoringSpec {
  std::optional<std::array<double, 2>> efficiency_wh_per_m;  // specific energy
  std::optional<std::array<double, 2>> power_w;              // mean power (the power variant)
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

// A range sensor (robot.yaml `sensors.range`): a 2D laser scanner, fixed or tilting, or a
// time-of-flight depth camera, whose point clouds feed the terrain map of thesis 3.5. Sensor
// frame: x along the optical axis (the scan's centre ray), y left, z up.
enum class RangeSensorKind { Laser, TofCamera };

struct RangeSensorSpec {
  std::string name;
  RangeSensorKind kind = RangeSensorKind::Laser;
  int line = 0;   // of its entry in robot.yaml, for messages
  int link = -1;  // mount link
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();  // sensor frame in the link frame
  // Laser: the fan in the sensor's x-y plane, `fov_deg` wide, one ray every `resolution_deg`.
  double fov_deg = 240.0;
  double resolution_deg = 0.36;
  // Laser tilt about the sensor's y axis (positive: looking down), a triangle wave from tilt_min
  // to tilt_max and back `tilt_rate_hz` times a second; 0 / 0 / 0 for a fixed scanner.
  double tilt_min_deg = 0.0, tilt_max_deg = 0.0, tilt_rate_hz = 0.0;
  // ToF camera: a pinhole image of width x height pixels over fov_h x fov_v.
  double fov_h_deg = 0.0, fov_v_deg = 0.0;
  int width = 0, height = 0;
  double rate_hz = 10.0;                        // scans (images) per simulated second
  double min_range_m = 0.0, max_range_m = 4.0;  // a surface outside is no return
  // Range noise, Gaussian along the ray: sigma = noise_sigma_m + noise_sigma_per_m * range.
  double noise_sigma_m = 0.0, noise_sigma_per_m = 0.0;
  double dropout = 0.0;  // probability that a ray returns nothing
  bool tilting() const { return tilt_rate_hz > 0.0; }
  int rayCount() const;  // rays per scan (laser) or pixels per image (camera)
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
  PhysicsSpec physics;
  PowerSpec power;
  RobotScoringSpec scoring;
  SensorNoiseSpec noise;
  std::vector<RangeSensorSpec> range_sensors;
  ContactSpec foot_contact, body_contact;
  MeshCollision mesh_collision = MeshCollision::Trimesh;
  double max_roll_deg = 50.0, max_pitch_deg = 50.0;
  // robot.yaml `follower: {hold_cycles}`: the step cycles the trajectory follower holds each of
  // its commands for while no experience is kept (app StationOptions::follow_hold_driving_cycles
  // when that is unset; 0 .. 10). Each command change blends the behavior anew: a robot that
  // falls more when its commands change often declares a longer hold.
  double follow_hold_cycles = 0.5;
  // robot.yaml `follower: {max_velocity_x}`: the trajectory follower's top forward speed (m/s,
  // 0.01 .. 1), the velocity_x it commands on a straight path where no --max-velocity is given
  // (app StationOptions::follow_max_velocity_x unset). The thesis' follower for SpaceClimber
  // commanded 0 .. 0.15 m/s (5.3.1); 0.1 for a robot that declares none.
  double follow_max_velocity_x = 0.1;
  // The speeds robot.yaml and every --max-velocity accept for it (m/s).
  static constexpr double kMinFollowVelocity = 0.01, kMaxFollowVelocity = 1.0;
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
// line or field, and the reason. Mesh URIs resolve through robotPackagePath() (core/resources.h).
RobotDescription loadRobotDescription(const std::string& dir);

// Reads only a URDF file into links and joints (base_link = the root, no legs), as
// loadRobotDescription does; `ebba robot init` starts from this. See core/urdf_loader.h.
RobotDescription loadUrdfDescription(const std::string& urdf_file);

}  // namespace ebba
