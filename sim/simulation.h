// Simulation: one robot on one track in an ODE world, advanced in fixed physics steps.
// The Station drives it through joint targets and reads the robot's sensors; ground truth and
// the render-neutral snapshot are for scoring and the 3D view.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "core/robot_description.h"
#include "sim/robot.h"
#include "sim/snapshot.h"
#include "sim/terrain.h"
#include "sim/track.h"
#include "sim/world.h"

namespace ebba::sim {

struct SimulationOptions {
  // The physics; unset, the robot's own (robotPhysics: robot.yaml's `physics:` section over the
  // defaults).
  std::optional<PhysicsParams> physics;
  uint64_t seed = 0;  // sensor noise
};

class Simulation {
 public:
  Simulation(std::shared_ptr<const RobotDescription> robot, std::shared_ptr<const TrackSpec> track,
             const SimulationOptions& options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // One physics step: servos, collision and integration, sensors. Returns false once the
  // physics diverged (NaN or exploding speeds); the caller must stop.
  bool step();
  // Steps until `seconds` of simulated time have passed or the physics diverged.
  bool run(double seconds);

  // Puts the robot back in its stand pose at (x, y, yaw) on the terrain.
  void placeRobot(double x, double y, double yaw_rad);
  void placeRobotAtStart();

  double time() const { return world_->time(); }
  bool diverged() const { return world_->diverged(); }
  double maxPenetration() const { return max_penetration_; }

  World& world() { return *world_; }
  const World& world() const { return *world_; }
  Robot& robot() { return *robot_; }
  const Robot& robot() const { return *robot_; }
  const Terrain& terrain() const { return *terrain_; }
  const TrackSpec& track() const { return *track_; }
  const RobotDescription& robotDescription() const { return *robot_desc_; }

  Snapshot snapshot() const;
  // Hash of the exact dynamic state (every body pose and velocity): equal hashes mean
  // bit-identical trajectories so far when taken at the same steps.
  uint64_t stateHash() const;

 private:
  std::shared_ptr<const RobotDescription> robot_desc_;
  std::shared_ptr<const TrackSpec> track_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Terrain> terrain_;  // destroyed before the world
  std::unique_ptr<Robot> robot_;
  std::shared_ptr<const std::vector<Eigen::Vector3d>> path3d_;  // path on the terrain
  double max_penetration_ = 0.0;
};

}  // namespace ebba::sim
