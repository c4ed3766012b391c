#include "sim/simulation.h"

#include "core/convex_hull.h"
#include "core/units.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ebba::sim {

Simulation::Simulation(std::shared_ptr<const RobotDescription> robot,
                       std::shared_ptr<const TrackSpec> track, const SimulationOptions& options)
    : robot_desc_(std::move(robot)), track_(std::move(track)) {
  world_ = std::make_unique<World>(options.physics ? *options.physics : robotPhysics(*robot_desc_));
  terrain_ = std::make_unique<Terrain>(*world_, *track_);
  robot_ = std::make_unique<Robot>(*world_, *robot_desc_, 0, options.seed);
  placeRobotAtStart();
  path3d_ = terrain_->pathOnTerrain(0.05, 0.0);
}

Simulation::~Simulation() {
  robot_.reset();
  terrain_.reset();
  world_.reset();
}

void Simulation::placeRobot(double x, double y, double yaw_rad) {
  robot_->placeStanding(x, y, yaw_rad,
                        [this](double px, double py) { return terrain_->heightAt(px, py); });
}

void Simulation::placeRobotAtStart() {
  placeRobot(track_->start.x, track_->start.y, deg2rad(track_->start.yaw_deg));
}

bool Simulation::step() {
  if (world_->diverged()) return false;
  robot_->applyServos();
  const bool ok = world_->step();
  robot_->updateSensors(*world_);
  if (world_->lastMaxPenetration() > max_penetration_) {
    max_penetration_ = world_->lastMaxPenetration();
  }
  return ok;
}

bool Simulation::run(double seconds) {
  const long long n = std::llround(seconds / world_->params().step_s);
  for (long long i = 0; i < n; ++i) {
    if (!step()) return false;
  }
  return true;
}

Snapshot Simulation::snapshot() const {
  Snapshot s;
  s.time_s = world_->time();
  s.terrain = terrain_->staticShapes();
  robot_->appendShapes(s.robot);
  s.path = path3d_;
  s.contact_points = robot_->contactPoints();
  // Support polygon: one point per foot in contact (the mean of its contacts), convex hull
  // (core/convex_hull.h); the COM of all bodies projected down onto the terrain.
  std::vector<Eigen::Vector2d> feet;
  const auto& force = robot_->sensors().foot_force;
  std::vector<Eigen::Vector3d> sum(force.size(), Eigen::Vector3d::Zero());
  std::vector<int> count(force.size(), 0);
  for (const ContactRecord& c : world_->contacts()) {
    if (c.foot >= 0 && c.foot < static_cast<int>(sum.size())) {
      sum[c.foot] += c.position;
      ++count[c.foot];
    }
  }
  double zMean = 0.0;
  for (size_t i = 0; i < sum.size(); ++i) {
    if (count[i] == 0) continue;
    const Eigen::Vector3d p = sum[i] / count[i];
    feet.emplace_back(p.x(), p.y());
    zMean += p.z();
  }
  if (!feet.empty()) zMean /= static_cast<double>(feet.size());
  std::vector<int> order, hull;
  convexHullXY(feet, 0.0, order, hull);
  if (feet.size() > 1) {
    for (int i : hull) {
      s.support_polygon.emplace_back(feet[static_cast<size_t>(i)].x(),
                                     feet[static_cast<size_t>(i)].y(), zMean + 0.005);
    }
  }
  double m = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  robot_->forEachBody([&](dBodyID b) {
    dMass mass;
    dBodyGetMass(b, &mass);
    const dReal* p = dBodyGetPosition(b);
    com += mass.mass * Eigen::Vector3d(p[0], p[1], p[2]);
    m += mass.mass;
  });
  if (m > 0.0) com /= m;
  s.com_ground = Eigen::Vector3d(com.x(), com.y(), terrain_->heightAt(com.x(), com.y()) + 0.006);
  const BaseState base = robot_->groundTruth();
  s.base_position = base.position;
  s.base_yaw = base.rpy().z();
  return s;
}

uint64_t Simulation::stateHash() const {
  // FNV-1a over the bytes of every body's position, orientation and velocities.
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const dReal* v, int n) {
    unsigned char bytes[sizeof(dReal)];
    for (int i = 0; i < n; ++i) {
      std::memcpy(bytes, &v[i], sizeof(dReal));
      for (unsigned char b : bytes) {
        h ^= b;
        h *= 1099511628211ull;
      }
    }
  };
  robot_->forEachBody([&](dBodyID b) {
    mix(dBodyGetPosition(b), 3);
    mix(dBodyGetQuaternion(b), 4);
    mix(dBodyGetLinearVel(b), 3);
    mix(dBodyGetAngularVel(b), 3);
  });
  return h;
}

}  // namespace ebba::sim
