// RunScorer: the scores of a run (thesis 5.3.1), for operators and autonomous runs alike:
// position accuracy (distance to the path), efficiency (energy per path distance between the
// robot's limits), stability (mean dsa), failures, completion, the overall mean, and a trace of
// the scores along the path. The limits come from the track's `scoring` section.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "app/station/station.h"

namespace ebba::app {

struct RunScores {
  double accuracy = 0.0, efficiency = 0.0, stability = 0.0;  // percent
  int failures = 0;
  bool completed = false;
  double progress = 0.0;  // share of the path covered, 0..1
  double overall = 0.0;   // percent
  nlohmann::json json() const;
};

class RunScorer {
 public:
  explicit RunScorer(const Station& station);
  // Once per control period (after the Station's control step).
  void sample(const Station& station);
  RunScores scores() const;
  const nlohmann::json& trace() const { return trace_; }
  double energyWh() const { return energy_wh_; }

 private:
  sim::ScoringLimits limits_;
  std::array<double, 2> efficiency_limits_{0.7, 1.4};
  double path_length_ = 1.0;
  double acc_sum_ = 0.0, dsa_sum_ = 0.0;
  long n_ = 0, dsa_n_ = 0;
  long long seen_experiences_ = 0;
  double energy_wh_ = 0.0;
  double progress_m_ = 0.0;
  int failures_at_start_ = 0, failures_ = 0;  // the Station counts failures (5.3.1)
  bool completed_ = false;
  double next_trace_m_ = 0.0;
  nlohmann::json trace_ = nlohmann::json::array();
};

}  // namespace ebba::app
