// Robot: a robot description built into an ODE World. Joints are position-controlled servos
// (targets in, velocity- and torque-limited like real drives, no other way to move a joint);
// sensors read like the real robots' (joint position/velocity/torque, foot forces, IMU), with
// optional seeded noise. Ground truth of the base is separate and meant for scoring only.
#pragma once

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "core/robot_description.h"
#include "sim/snapshot.h"
#include "sim/world.h"

namespace ebba::sim {

struct ImuReading {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // base in world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       // base frame (rad/s)
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();    // base frame, specific force
  // The specific force integrated at the physics rate since the simulation began, in the world
  // frame (m/s): what a strapdown IMU's delta-velocity output sums to. Its difference over a
  // period is the base's velocity change minus g times the period, with the accelerometer's
  // noise (the same draws as linear_acceleration) as a random walk. A consumer reading at a
  // lower rate misses nothing of the motion between its reads, which linear_acceleration, one
  // physics step's value, would.
  Eigen::Vector3d delta_velocity = Eigen::Vector3d::Zero();
  // The gyro's rate integrated at the physics rate since the simulation began, base frame (rad,
  // noise included): a strapdown IMU's delta-angle output summed. Its difference over a period
  // is the period's mean body rate times the period, which one physics step's
  // angular_velocity, read once per control period, is not when the body vibrates.
  Eigen::Vector3d delta_angle = Eigen::Vector3d::Zero();
};

// What the robot's own sensors report; vectors are indexed like RobotDescription::actuated
// (joints) and RobotDescription::legs (feet).
struct SensorReadings {
  double time_s = 0.0;
  std::vector<double> joint_position, joint_velocity, joint_torque;
  std::vector<Eigen::Vector3d> foot_force;  // force of the ground on each foot, base frame (N)
  ImuReading imu;
};

// How often each drive ran at a limit, in physics steps: its servo's velocity command clipped
// to the drive's speed, and its torque at the effort limit. A gait whose trajectories ask more
// than the drives give shows here (thesis 7.2: "too quick step cycles cause trajectories that
// cannot be followed by the joints").
struct DriveLimitCounts {
  long long steps = 0;
  std::vector<long long> speed, torque;  // per actuated joint
};

struct BaseState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   // world frame
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // world frame
  // Roll, pitch, yaw (rad) of the ZYX convention.
  Eigen::Vector3d rpy() const;
};

class Robot {
 public:
  // Builds the robot with its base at `base` and the joints at `q` (default: stand pose).
  Robot(World& world, const RobotDescription& desc, int robot_index, uint64_t seed);
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  const RobotDescription& description() const { return desc_; }
  // Its index in the world (ContactRecord::robot).
  int index() const { return index_; }

  // Teleports the robot: base pose and joint angles, all velocities zero, targets = q.
  void setPose(const Eigen::Isometry3d& base, const std::vector<double>& q);
  // Places the robot in its stand pose at (x, y, yaw) with the lowest foot `clearance` above the
  // terrain given by heightAt.
  void placeStanding(double x, double y, double yaw_rad,
                     const std::function<double(double, double)>& heightAt,
                     double clearance = 0.002);

  // Servo targets per actuated joint (rad), clamped to the joint limits.
  void setJointTargets(const std::vector<double>& q);
  const std::vector<double>& jointTargets() const { return targets_; }

  // Before every physics step: the servo law sets each joint motor.
  void applyServos();
  // After every physics step: reads the sensors from the world's state and contact feedback.
  void updateSensors(const World& world);
  // With the warm start on: what updateSensors carries from a step to the next one (the hinges'
  // last wrenches), without the sensors. A loop that steps the bare physics (World::stepBare,
  // the benchmarks' baseline) calls it after each step, so that it walks the same motion.
  void carryWarmStart();

  const SensorReadings& sensors() const { return sensors_; }
  // Counted since the robot was built (differences of two readings give a window's).
  const DriveLimitCounts& driveLimits() const { return drive_limits_; }
  BaseState groundTruth() const;
  // Exact joint angles (no noise), for tests and hashing.
  std::vector<double> trueJointPositions() const;
  // Ground-truth foot contact positions of the last step (world frame).
  const std::vector<Eigen::Vector3d>& contactPoints() const { return contact_points_; }
  // Whether the base body (not a leg segment) touches the terrain: belly contact or tip-over.
  bool bodyTouchesGround() const { return body_contact_; }
  // Whether any leg segment other than a foot touches the terrain (shin on an edge).
  bool legSegmentTouches() const { return leg_contact_; }

  // What the 3D view draws: the collision shapes, except for links with a mesh visual, which
  // show their URDF visuals instead (meshes with the URDF's scale and colour).
  void appendShapes(std::vector<Shape>& out) const;
  double totalMass() const { return total_mass_; }
  int bodyCount() const { return static_cast<int>(bodies_.size()); }
  template <typename F>
  void forEachBody(F&& f) const {
    for (const Body& b : bodies_) f(b.id);
  }

 private:
  struct Body {
    dBodyID id = nullptr;
    int root_link = -1;
    // Pose of each merged link relative to the body frame (the body origin is its COM).
    std::vector<std::pair<int, Eigen::Isometry3d>> links;
  };
  struct Geom {
    dGeomID id = nullptr;
    int body = -1;
    int link = -1;
    CollisionSpec spec;
    std::shared_ptr<const std::string> mesh_file;  // Mesh: for the snapshot's shapes
  };
  // A URDF visual drawn instead of its link's collision shapes (links with mesh visuals).
  struct Visual {
    int body = -1;
    Eigen::Isometry3d in_body = Eigen::Isometry3d::Identity();
    Shape shape;  // kind, size, colour and mesh; the pose is filled per snapshot
  };
  struct Servo {
    dJointID id = nullptr;
    int joint = -1;  // index in desc_.joints
    int body1 = -1;  // child body (ODE body1) and parent body (body2)
    int body2 = -1;
    dJointFeedback feedback{};
    // Warm start (PhysicsParams::warm_start): the wrench of the hinge's position rows on the
    // child (world frame): the force at the anchor and the torque normal to the axis.
    Eigen::Vector3d warm_force = Eigen::Vector3d::Zero();
    Eigen::Vector3d warm_torque = Eigen::Vector3d::Zero();
    double warm_drive = 0.0;          // the drive's torque of the last step (N m)
    double warm_drive_applied = 0.0;  // of it, what this step applies outside the motor row
  };

  Eigen::Isometry3d bodyPose(int b) const;
  void buildVisuals();
  void applyWarmStart();
  // Servo i's wrench of the last step on its child (world frame): the torque (into `torque`)
  // and the hinge axis (into `axis`); returns the drive's torque about the axis.
  double lastStepWrench(size_t i, Eigen::Vector3d* torque, Eigen::Vector3d* axis) const;
  // The warm start's wrenches for the next step from servo i's last one.
  void carryOver(size_t i, const Eigen::Vector3d& t, const Eigen::Vector3d& ax, double tau);
  double noise(double sigma);

  World& world_;
  const RobotDescription& desc_;
  int index_;
  std::vector<Body> bodies_;
  std::vector<int> link_body_;                   // link -> body
  std::vector<Eigen::Isometry3d> link_in_body_;  // link frame in its body frame
  std::vector<Geom> geoms_;
  std::vector<Visual> visuals_;
  std::vector<bool> link_drawn_by_visuals_;
  std::vector<Servo> servos_;  // one per actuated joint, same order
  std::vector<double> targets_;
  SensorReadings sensors_;
  DriveLimitCounts drive_limits_;
  std::vector<Eigen::Vector3d> contact_points_;
  Eigen::Vector3d prev_base_velocity_ = Eigen::Vector3d::Zero();
  bool have_prev_velocity_ = false;
  bool body_contact_ = false;
  bool leg_contact_ = false;
  double total_mass_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace ebba::sim
