// Range sensors of the simulation (robot.yaml `sensors.range`): 2D laser scanners, fixed or
// tilting, and time-of-flight depth cameras, ray-cast against exactly the terrain geometries the
// feet touch, never the robot, with seeded range noise and dropout. Their point clouds are the
// input of the terrain map of thesis 3.5 (multi-level surface map, state context).
#pragma once

#include <ode/ode.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/robot_description.h"
#include "sim/world.h"

namespace ebba::sim {

class Simulation;

// Exact ray intersection with the World's terrain space (plane, boxes, heightfields: what
// Terrain builds and the feet collide with) through ODE ray geometries and dCollide. The robot
// space is never queried, so a ray passes through the robot's own links.
class TerrainRayCaster {
 public:
  explicit TerrainRayCaster(const World& world);
  ~TerrainRayCaster();
  TerrainRayCaster(const TerrainRayCaster&) = delete;
  TerrainRayCaster& operator=(const TerrainRayCaster&) = delete;

  // Distance along the unit direction `dir` from `origin` to the first terrain surface within
  // `max_range`, or nothing. Not concurrent with World::step() or another cast on this caster.
  std::optional<double> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                             double max_range) const;

 private:
  dSpaceID space_;
  dGeomID ray_;
  dGeomID segment_;  // pieces of the ray, for heightfields
};

// One scan of a laser (one line) or one depth image, in the world frame.
struct RangeScan {
  int sensor = -1;  // index in RobotDescription::range_sensors
  std::string name;
  double time_s = 0.0;
  double tilt_rad = 0.0;                                   // laser tilt at the scan
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // sensor frame in the world
  // Per ray: the measured point (a return, noise included) or, for no return, the ray's end at
  // max range; `hit` tells which; `range` is the measured range (max range for no return).
  std::vector<Eigen::Vector3d> points;
  std::vector<float> range;
  std::vector<uint8_t> hit;
  size_t hits() const;
};

// One range sensor: the ray directions of its spec, its tilt and its own noise generator
// (seeded from the simulation seed and the sensor index, independent of ODE's and the robot's).
class RangeSensor {
 public:
  RangeSensor(const RangeSensorSpec& spec, int index, uint64_t seed);

  const RangeSensorSpec& spec() const { return spec_; }
  // Unit ray directions in the sensor frame: laser left to right (-fov/2 .. +fov/2 about z),
  // camera row-major from the top-left pixel.
  const std::vector<Eigen::Vector3d>& directions() const { return dirs_; }
  // Tilt (rad, about the sensor's y axis, positive looking down) at simulated time t.
  double tiltAt(double t) const;
  // The sensor frame in the world given its mount link's world pose, at time t.
  Eigen::Isometry3d pose(const Eigen::Isometry3d& link_in_world, double t) const;
  // One scan at time t. Every ray draws one noise and one dropout sample, hit or not, so the
  // generator's stream does not depend on the terrain.
  RangeScan scan(const TerrainRayCaster& caster, const Eigen::Isometry3d& link_in_world, double t);

 private:
  RangeSensorSpec spec_;
  int index_;
  std::vector<Eigen::Vector3d> dirs_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

// The robot's range sensors on a Simulation, each scanned at its own rate. Kept outside
// Simulation::step so that a run without perception pays nothing and its physics is unchanged;
// scanning only reads the world.
class RangeSensors {
 public:
  RangeSensors(Simulation& sim, uint64_t seed);

  size_t size() const { return sensors_.size(); }
  const RangeSensor& sensor(size_t i) const { return sensors_[i]; }
  int find(const std::string& name) const;  // -1 if none

  // Scans of every sensor whose next scan time (multiples of 1 / rate from t = 0) the simulation
  // has reached; call after each step. A sensor that fell behind scans once and skips the rest.
  std::vector<RangeScan> poll();
  // One scan of sensor i now, outside its schedule.
  RangeScan scanNow(size_t i);
  // World pose of a robot link from the base ground truth and the exact joint angles.
  Eigen::Isometry3d linkPose(int link) const;

 private:
  Simulation& sim_;
  TerrainRayCaster caster_;
  std::vector<RangeSensor> sensors_;
  std::vector<long long> next_;  // index of each sensor's next scan time
};

}  // namespace ebba::sim
