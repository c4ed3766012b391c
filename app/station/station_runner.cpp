#include "app/station/station_runner.h"

#include <chrono>
#include <cmath>

namespace ebba::app {

using Clock = std::chrono::steady_clock;

StationRunner::StationRunner(Station& station) : station_(station) {}

StationRunner::~StationRunner() {
  stop();
}

void StationRunner::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { loop(); });
}

void StationRunner::stop() {
  if (!running_.exchange(false)) return;
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void StationRunner::setSpeed(double factor) {
  speed_ = factor < 0.0 ? 0.0 : factor;
  wake_.notify_all();
}

void StationRunner::setPaused(bool paused) {
  paused_ = paused;
  wake_.notify_all();
}

void StationRunner::singleStep(double seconds) {
  const double dt = station_.simulation().world().params().step_s;
  single_steps_ += std::max(1LL, static_cast<long long>(std::llround(seconds / dt)));
  wake_.notify_all();
}

void StationRunner::pauseAt(double t) {
  pause_at_ = t;
}

bool StationRunner::safeStep() {
  // A failing step (a bad configurator input, a library error) pauses the station with the
  // message instead of ending the program.
  try {
    return station_.step();
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = e.what();
    return false;
  }
}

void StationRunner::loop() {
  // Pacing: simulated time follows wall time times the speed; the reference is re-anchored
  // whenever the speed changes or the runner was paused, so there is no catching up.
  auto anchorWall = Clock::now();
  double anchorSim = station_.time();
  double anchorSpeed = speed_.load();
  auto rtfWall = Clock::now();
  double rtfSim = station_.time();
  bool wasPaused = true;
  while (running_) {
    const double limit = pause_at_.load();
    if (limit >= 0.0 && station_.time() >= limit - 1e-9 && !paused_) paused_ = true;
    if (paused_ && !wasPaused) station_.publishSnapshot();
    if (paused_ && single_steps_ == 0) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(20));
      wasPaused = true;
      rtf_ = 0.0;
      continue;
    }
    if (paused_) {
      --single_steps_;
      safeStep();
      if (single_steps_ == 0) station_.publishSnapshot();
      continue;
    }
    const double speed = speed_.load();
    if (wasPaused || speed != anchorSpeed) {
      anchorWall = Clock::now();
      anchorSim = station_.time();
      anchorSpeed = speed;
      wasPaused = false;
    }
    // Run in slices of about 5 ms of simulated time, then check the pacing.
    for (int i = 0; i < 5; ++i) {
      if (!safeStep()) {
        paused_ = true;  // diverged or failed: stop and let the user see it
        break;
      }
    }
    const auto now = Clock::now();
    if (speed > 0.0) {
      const double ahead = (station_.time() - anchorSim) / speed -
                           std::chrono::duration<double>(now - anchorWall).count();
      if (ahead > 0.001) {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait_for(lock, std::chrono::duration<double>(ahead));
      }
    }
    const double span = std::chrono::duration<double>(now - rtfWall).count();
    if (span >= 1.0) {
      rtf_ = (station_.time() - rtfSim) / span;
      rtfWall = now;
      rtfSim = station_.time();
    }
  }
}

}  // namespace ebba::app
