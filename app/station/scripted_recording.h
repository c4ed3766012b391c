// A scripted operator's recording (`ebba record`, the standard knowledge bases, the operators
// experiment): the operator of a schedule drives a scenario through a Session that records
// every evaluated step cycle into the library of the session options.
#pragma once

#include <functional>
#include <string>

#include "app/station/run_scorer.h"
#include "app/station/scenario.h"
#include "app/station/session.h"
#include "control/behavior.h"

namespace ebba::app {

struct RecordingResult {
  long long stored = 0, behaviors = 0, discarded = 0;  // experiences, their behaviors, cycles
  int falls = 0;
  double time_s = 0.0;
  RunScores scores;  // the operator's run, scored as 5.3.1
  bool diverged = false;
};

// Loads `schedule_file` (InputError naming the file, line and field), drives until it ends (or
// `max_time_s` > 0 of simulated time) or the path is done, and stores as `options` say
// (recording is switched on). `on_stored` sees every stored experience, `on_clamp` every
// scheduled value the robot's limits clamped.
RecordingResult recordScripted(
    const Scenario& scenario, const std::string& schedule_file, SessionOptions options,
    double max_time_s = 0.0,
    const std::function<void(const adaptation::Experience&)>& on_stored = {},
    const std::function<void(const control::ClampReport&)>& on_clamp = {});

}  // namespace ebba::app
