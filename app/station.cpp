#include "app/station.h"

namespace ebba::app {

Station::Station(const Scenario& scenario, const StationOptions& options)
    : scenario_(scenario), options_(options) {
  sim_ = std::make_unique<sim::Simulation>(scenario_.robot, scenario_.track, options_.sim);
  publishSnapshot();
}

void Station::post(Command command) {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  queue_.push_back(std::move(command));
}

bool Station::step() {
  std::vector<Command> pending;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    pending.swap(queue_);
  }
  for (auto& c : pending) c(*this);
  if (sim_->diverged()) return false;
  const bool ok = sim_->step();
  if (sim_->time() >= next_snapshot_time_ || !ok) publishSnapshot();
  return ok;
}

void Station::publishSnapshot() {
  auto s = std::make_shared<const sim::Snapshot>(sim_->snapshot());
  next_snapshot_time_ = sim_->time() + options_.snapshot_period_s;
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  snapshot_ = std::move(s);
}

std::shared_ptr<const sim::Snapshot> Station::snapshot() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return snapshot_;
}

}  // namespace ebba::app
