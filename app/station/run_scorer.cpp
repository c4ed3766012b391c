#include "app/station/run_scorer.h"

#include <cmath>
#include <limits>

#include "core/input_error.h"

namespace ebba::app {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json RunScores::json() const {
  return {{"accuracy", accuracy},
          {"efficiency", efficiency},
          {"stability", stability},
          {"failures", failures},
          {"completed", completed},
          {"overall", overall},
          {"progress", progress},
          {"failure_penalty_points", failure_penalty_points},
          {"energy_wh", energy_wh},
          {"wh_per_m", numberOrNull(wh_per_m)},
          {"mean_power_w", numberOrNull(mean_power_w)},
          {"mean_dsa_deg", numberOrNull(mean_dsa_deg)},
          {"efficiency_power",
           efficiency_power ? nlohmann::json(*efficiency_power) : nlohmann::json(nullptr)}};
}

RunScores RunScores::fromJson(const nlohmann::json& j) {
  auto num = [&](const char* key) {
    const auto it = j.find(key);
    return it == j.end() || it->is_null() ? kNaN : it->get<double>();
  };
  RunScores s;
  s.accuracy = j.at("accuracy").get<double>();
  s.efficiency = j.at("efficiency").get<double>();
  s.stability = j.at("stability").get<double>();
  s.failures = j.at("failures").get<int>();
  s.completed = j.at("completed").get<bool>();
  s.overall = j.at("overall").get<double>();
  s.progress = num("progress");
  s.failure_penalty_points = num("failure_penalty_points");
  s.energy_wh = num("energy_wh");
  s.wh_per_m = num("wh_per_m");
  s.mean_power_w = num("mean_power_w");
  s.mean_dsa_deg = num("mean_dsa_deg");
  if (j.contains("efficiency_power") && !j.at("efficiency_power").is_null()) {
    s.efficiency_power = j.at("efficiency_power").get<double>();
  }
  return s;
}

RunLimits runLimits(const sim::TrackSpec& track, const RobotDescription& robot) {
  RunLimits l;
  l.accuracy_m = track.scoring.accuracy_m;
  l.stability_dsa_deg = track.scoring.stability_dsa_deg;
  if (!robot.scoring.efficiency_wh_per_m) {
    throw InputError(robot.yaml_file, 0,
                     "field 'scoring.efficiency_wh_per_m': missing; a run of robot '" + robot.name +
                         "' cannot be scored without its efficiency limits [Wh/m scoring 100 %, "
                         "Wh/m scoring 0 %] (thesis 5.3.1)");
  }
  l.efficiency_wh_per_m = *robot.scoring.efficiency_wh_per_m;
  l.power_w = robot.scoring.power_w;
  return l;
}

RunScorer::RunScorer(const RunLimits& limits, double path_length_m)
    : limits_(limits), path_length_(std::max(1e-6, path_length_m)) {}

RunScorer::RunScorer(const Station& station)
    : RunScorer(runLimits(*station.scenario().track, *station.scenario().robot),
                station.follower().length()) {
  failures_at_start_ = station.status().failures;
  seen_cycles_ = station.evaluation().cyclesCompleted();
}

void RunScorer::sample(const Station& station) {
  RunSample s;
  s.time_s = station.time();
  s.dt = station.options().control.period_s;
  const control::PathProgress p =
      station.follower().project(station.status().base.position.head<2>());
  s.distance_to_path_m = p.distance;
  s.path_s_m = p.s;
  s.power_w = station.evaluation().instantPower();
  // Stability: the mean dsa of the step cycles walked (thesis 5.3.1: the average dsa). Every
  // completed cycle counts, the ones whose behavior changed too: those are not evaluated as
  // experiences, but a run whose configurator adapts at every cycle walked them all the same
  // (counting only the evaluated ones scored such a run 0 %, or by its few unchanged cycles).
  const EvaluationPipeline& ev = station.evaluation();
  if (ev.cyclesCompleted() != seen_cycles_) {
    seen_cycles_ = ev.cyclesCompleted();
    s.cycle_dsa_deg = ev.lastCyclePerformance().dsa;
  }
  s.failures = station.status().failures - failures_at_start_;
  s.path_done = station.status().path_done;
  const control::VelocityCommand& c = station.status().command;
  s.commanded = c.vx != 0.0 || c.vy != 0.0 || c.vrot != 0.0;
  sample(s);
}

void RunScorer::sample(const RunSample& s) {
  if (std::isnan(first_time_s_)) first_time_s_ = s.time_s - s.dt;  // the run's start
  last_time_s_ = s.time_s;
  progress_m_ = std::max(progress_m_, s.path_s_m);
  // 5.3.1 scores the traversal from start to finish: the samples before the robot sets off (an
  // idle station, an operator still tuning at the start) and after it arrived are no part of
  // it, so standing at the start on the path scores neither accuracy nor energy.
  const bool under_way = !completed_ && (s.commanded || progress_m_ >= kMinProgressM);
  if (under_way) {
    acc_sum_ += sim::ScoringLimits::normalize(s.distance_to_path_m, limits_.accuracy_m);
    ++n_;
    if (std::isfinite(s.power_w) && s.dt > 0.0) {
      energy_wh_ += s.power_w * s.dt / 3600.0;
      active_s_ += s.dt;
    }
    if (s.cycle_dsa_deg && std::isfinite(*s.cycle_dsa_deg)) {
      dsa_sum_ += *s.cycle_dsa_deg;
      ++dsa_n_;
    }
  }
  completed_ = completed_ || s.path_done;
  failures_ = s.failures;
  if (progress_m_ >= next_trace_m_ && (under_way || completed_)) {
    next_trace_m_ += 0.5;
    const RunScores now = scores();
    nlohmann::json row = now.json();
    row["s_m"] = progress_m_;
    row["t_s"] = s.time_s;
    trace_.push_back(row);
    points_.push_back(tracePoint(now, s.time_s - first_time_s_));
  }
}

adaptation::RunTracePoint RunScorer::tracePoint(const RunScores& now, double t_s) const {
  adaptation::RunTracePoint p;
  p.s_m = progress_m_;
  p.t_s = t_s;
  p.accuracy = now.accuracy;
  p.efficiency = now.efficiency;
  p.stability = now.stability;
  p.overall = now.overall;
  p.failures = now.failures;
  return p;
}

std::vector<adaptation::RunTracePoint> RunScorer::closedTrace() const {
  std::vector<adaptation::RunTracePoint> out = points_;
  if (std::isnan(last_time_s_) || out.empty()) return out;  // never under way: no trace
  const double t = last_time_s_ - first_time_s_;
  if (out.back().t_s < t) out.push_back(tracePoint(scores(), t));
  return out;
}

RunScores RunScorer::scores() const {
  RunScores s;
  s.accuracy = n_ ? 100.0 * acc_sum_ / n_ : 0.0;
  // Specific energy (5.3.1): the energy of the run over the distance of the path covered.
  s.energy_wh = energy_wh_;
  s.wh_per_m = progress_m_ >= kMinProgressM ? energy_wh_ / progress_m_ : kNaN;
  s.efficiency = std::isfinite(s.wh_per_m) ? 100.0 * sim::ScoringLimits::normalize(
                                                         s.wh_per_m, limits_.efficiency_wh_per_m)
                                           : 0.0;
  s.mean_power_w = active_s_ > 0.0 ? energy_wh_ * 3600.0 / active_s_ : kNaN;
  if (limits_.power_w) {
    s.efficiency_power =
        std::isfinite(s.mean_power_w)
            ? 100.0 * sim::ScoringLimits::normalize(s.mean_power_w, *limits_.power_w)
            : 0.0;
  }
  s.mean_dsa_deg = dsa_n_ ? dsa_sum_ / dsa_n_ : kNaN;
  s.stability =
      dsa_n_ ? 100.0 * sim::ScoringLimits::normalize(s.mean_dsa_deg, limits_.stability_dsa_deg)
             : 0.0;
  s.failures = failures_;
  s.completed = completed_;
  s.progress = std::min(1.0, progress_m_ / path_length_);
  s.failure_penalty_points = kFailurePenaltyPoints;
  // The overall score: the equally weighted mean of accuracy, efficiency, stability and
  // completion (percent of the path; 100 % once completed), less the failure penalty.
  s.overall = overallOf(s);
  return s;
}

double overallOf(const RunScores& s) {
  const double o =
      (s.accuracy + s.efficiency + s.stability + 100.0 * (s.completed ? 1.0 : s.progress)) / 4.0;
  return std::max(0.0, o - RunScorer::kFailurePenaltyPoints * s.failures);
}

RunScores rescore(const RunScores& in, const std::array<double, 2>& efficiency_wh_per_m,
                  const std::array<double, 2>& stability_dsa_deg) {
  RunScores s = in;
  s.efficiency = std::isfinite(s.wh_per_m)
                     ? 100.0 * sim::ScoringLimits::normalize(s.wh_per_m, efficiency_wh_per_m)
                     : 0.0;
  s.stability = std::isfinite(s.mean_dsa_deg)
                    ? 100.0 * sim::ScoringLimits::normalize(s.mean_dsa_deg, stability_dsa_deg)
                    : 0.0;
  s.overall = overallOf(s);
  return s;
}

}  // namespace ebba::app
