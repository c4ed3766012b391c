#include "app/station/run_scorer.h"

#include <cmath>

namespace ebba::app {

nlohmann::json RunScores::json() const {
  return {{"accuracy", accuracy}, {"efficiency", efficiency}, {"stability", stability},
          {"failures", failures}, {"completed", completed},   {"overall", overall},
          {"progress", progress}};
}

RunScorer::RunScorer(const Station& station)
    : limits_(station.scenario().track->scoring), failures_at_start_(station.status().failures) {
  auto it = limits_.efficiency_wh_per_m.find(station.scenario().robot->name);
  if (it != limits_.efficiency_wh_per_m.end()) efficiency_limits_ = it->second;
  path_length_ = std::max(1e-6, station.follower().length());
}

void RunScorer::sample(const Station& station) {
  const double dt = station.options().control.period_s;
  const control::PathProgress p =
      station.follower().project(station.status().base.position.head<2>());
  acc_sum_ += sim::ScoringLimits::normalize(p.distance, limits_.accuracy_m);
  ++n_;
  // Stability: the mean dsa of the evaluated step cycles (thesis 5.3.1: the average dsa).
  if (station.experiencesEvaluated() != seen_experiences_ && station.lastExperience()) {
    seen_experiences_ = station.experiencesEvaluated();
    const double dsa = station.lastExperience()->p[6];
    if (std::isfinite(dsa)) {
      dsa_sum_ += dsa;
      ++dsa_n_;
    }
  }
  const double power = station.evaluation().instantPower();
  if (std::isfinite(power)) energy_wh_ += power * dt / 3600.0;
  progress_m_ = std::max(progress_m_, p.s);
  completed_ = completed_ || station.status().path_done;
  failures_ = station.status().failures - failures_at_start_;
  if (progress_m_ >= next_trace_m_) {
    next_trace_m_ += 0.5;
    const RunScores s = scores();
    nlohmann::json row = s.json();
    row["s_m"] = progress_m_;
    row["t_s"] = station.time();
    trace_.push_back(row);
  }
}

RunScores RunScorer::scores() const {
  RunScores s;
  s.accuracy = n_ ? 100.0 * acc_sum_ / n_ : 0.0;
  const double whPerM = progress_m_ > 0.05 ? energy_wh_ / progress_m_ : efficiency_limits_[1];
  s.efficiency = 100.0 * sim::ScoringLimits::normalize(whPerM, efficiency_limits_);
  s.stability =
      dsa_n_ ? 100.0 * sim::ScoringLimits::normalize(dsa_sum_ / dsa_n_, limits_.stability_dsa_deg)
             : 0.0;
  s.failures = failures_;
  s.completed = completed_;
  s.progress = std::min(1.0, progress_m_ / path_length_);
  // The overall score: the mean of accuracy, efficiency, stability and completion (percent of
  // the path), less 10 points per failure.
  s.overall =
      (s.accuracy + s.efficiency + s.stability + 100.0 * (completed_ ? 1.0 : s.progress)) / 4.0;
  s.overall = std::max(0.0, s.overall - 10.0 * failures_);
  return s;
}

}  // namespace ebba::app
