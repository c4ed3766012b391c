// StationRunner: runs a Station in a worker thread at a chosen speed (real time, x N, or as
// fast as possible), with pause and single step. The GUI thread only reads snapshots and posts
// commands; it never waits for the simulation.
// Threads: the worker thread is the station thread while the runner runs; every public method
// may be called from any thread (atomics, and the error under its mutex). The Station (and the
// Session that owns it) must not be stepped by anyone else while the runner runs.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "app/station/station.h"

namespace ebba::app {

class StationRunner {
 public:
  explicit StationRunner(Station& station);
  ~StationRunner();  // stops the thread

  void start();
  void stop();
  // Speed as a multiple of real time; 0 = as fast as possible.
  void setSpeed(double factor);
  double speed() const { return speed_.load(); }
  void setPaused(bool paused);
  bool paused() const { return paused_.load(); }
  // While paused: advance by this much simulated time (one physics step by default).
  void singleStep(double seconds = 0.0);
  // Pause by itself once the simulated time reaches t (e.g. --quit-after); <0 disables.
  void pauseAt(double t);
  // Measured over the last second of wall time.
  double realTimeFactor() const { return rtf_.load(); }
  bool running() const { return running_.load(); }
  // The error that stopped the simulation (an exception in a step); empty if none.
  std::string lastError() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }

 private:
  void loop();

  Station& station_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> paused_{false};
  std::atomic<double> speed_{1.0};
  std::atomic<double> rtf_{0.0};
  std::atomic<double> pause_at_{-1.0};
  std::atomic<long long> single_steps_{0};
  bool safeStep();
  mutable std::mutex mutex_;
  std::string error_;
  std::condition_variable wake_;
};

}  // namespace ebba::app
