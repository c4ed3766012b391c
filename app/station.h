// Station: owns the simulation (and, as the layers grow, control, evaluation, recording,
// scoring and the configurator) and advances them in one step(). Commands from other threads
// (GUI, tests) go through a thread-safe queue and are applied at step boundaries. Qt-free:
// the GUI and the CLI use the same Station.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "app/scenario.h"
#include "sim/simulation.h"

namespace ebba::app {

struct StationOptions {
  sim::SimulationOptions sim;
  double snapshot_period_s = 0.01;  // how often the render snapshot is refreshed (sim time)
};

class Station {
 public:
  using Command = std::function<void(Station&)>;

  explicit Station(const Scenario& scenario, const StationOptions& options = {});

  // Thread-safe: queue a command; it runs inside the next step(), before the physics.
  void post(Command command);
  // Applies queued commands and advances one physics step. Returns false once the physics
  // diverged (the station then stays stopped; see diverged()).
  bool step();

  double time() const { return sim_->time(); }
  bool diverged() const { return sim_->diverged(); }
  sim::Simulation& simulation() { return *sim_; }
  const Scenario& scenario() const { return scenario_; }

  // Thread-safe: the latest published render snapshot (never null after construction).
  std::shared_ptr<const sim::Snapshot> snapshot() const;
  // Publishes the current state now (the runner does so when it pauses).
  void publishSnapshot();

 private:
  Scenario scenario_;
  StationOptions options_;
  std::unique_ptr<sim::Simulation> sim_;
  mutable std::mutex queue_mutex_;
  std::vector<Command> queue_;
  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const sim::Snapshot> snapshot_;
  double next_snapshot_time_ = 0.0;
};

}  // namespace ebba::app
