// RunScorer: the scores of a run (thesis 5.3.1), for operators and autonomous runs alike:
// position accuracy (distance to the path), efficiency (energy per path distance between the
// robot's limits), stability (mean dsa), failures, completion, the overall mean, and a trace of
// the scores along the path. Accuracy and stability limits come from the track's `scoring`
// section, the efficiency limits from the robot's (robot.yaml `scoring`).
#pragma once

#include <array>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "adaptation/knowledge_base.h"
#include "app/station/station.h"

namespace ebba::app {

// The normalization limits of one run, each [value scoring 100 %, value scoring 0 %].
struct RunLimits {
  std::array<double, 2> accuracy_m{0.1, 0.5};
  std::array<double, 2> stability_dsa_deg{30.0, 0.0};
  std::array<double, 2> efficiency_wh_per_m{0.7, 1.4};
  std::optional<std::array<double, 2>> power_w;  // the power variant of efficiency, if given
};

// The track's accuracy and stability limits with the robot's efficiency limits. Throws
// InputError naming the robot's robot.yaml and the field when the robot has no efficiency
// limits (each robot spends its own energy per metre: there is no neutral default).
RunLimits runLimits(const sim::TrackSpec& track, const RobotDescription& robot);

// What the scorer reads of one control period (ground truth: scoring, not control).
struct RunSample {
  double time_s = 0.0;
  double dt = 0.0;                      // s since the previous sample
  double distance_to_path_m = 0.0;      // of the robot's base
  double path_s_m = 0.0;                // arc length of the base's projection onto the path
  double power_w = 0.0;                 // the evaluation's power feature (eq. 3.14); NaN: none
  std::optional<double> cycle_dsa_deg;  // mean dsa of a step cycle completed in this period
  int failures = 0;                     // since the start of the run
  bool path_done = false;
  bool commanded = false;  // a non-zero velocity command is in force
};

struct RunScores {
  double accuracy = 0.0, efficiency = 0.0, stability = 0.0;  // percent
  int failures = 0;
  bool completed = false;
  double progress = 0.0;                   // share of the path covered, 0..1
  double overall = 0.0;                    // percent
  double failure_penalty_points = 0.0;     // deducted from overall per failure (EBBA's addition)
  double energy_wh = 0.0;                  // spent while the run was under way
  double wh_per_m = 0.0;                   // energy per metre of path covered (NaN: no progress)
  double mean_power_w = 0.0;               // while under way (NaN: never under way)
  double mean_dsa_deg = 0.0;               // of the step cycles walked (NaN: none)
  std::optional<double> efficiency_power;  // percent, the power variant (robot's power_w)
  nlohmann::json json() const;
  // The inverse of json() (null numbers read as NaN); throws nlohmann's errors on a missing
  // field.
  static RunScores fromJson(const nlohmann::json& j);
};

// The overall score of 5.3.1: the equally weighted mean of accuracy, efficiency, stability and
// completion (percent of the path; 100 % once completed), less the failure penalty.
double overallOf(const RunScores& s);

// The same run under other efficiency and stability limits (thesis 5.3.2 normalizes efficiency
// to [0.45, 0.9] Wh/m and stability to [22, 11] deg): efficiency, stability and overall again
// from wh_per_m and mean_dsa_deg; accuracy, completion and failures as they were.
RunScores rescore(const RunScores& s, const std::array<double, 2>& efficiency_wh_per_m,
                  const std::array<double, 2>& stability_dsa_deg);

class RunScorer {
 public:
  // EBBA's addition to 5.3.1 (the thesis only marks a run with a tip-over as not completed):
  // every failure costs this many points of the overall score.
  static constexpr double kFailurePenaltyPoints = 10.0;
  // The run is under way once the robot is commanded to move or has covered this much path.
  static constexpr double kMinProgressM = 0.05;

  RunScorer(const RunLimits& limits, double path_length_m);
  // Limits from the Station's track and robot (runLimits), failures counted from now.
  explicit RunScorer(const Station& station);
  // Once per control period (after the Station's control step).
  void sample(const Station& station);
  void sample(const RunSample& s);
  RunScores scores() const;
  // Every 0.5 m of progress: the scores (json()) with s_m and t_s (the station's time).
  const nlohmann::json& trace() const { return trace_; }
  // The same points as the library stores them (t_s from the scorer's first sample).
  const std::vector<adaptation::RunTracePoint>& tracePoints() const { return points_; }
  // The trace as a closed run keeps it: tracePoints() and, unless it is there already, the
  // point of the latest sample (the run's end, with the scores the run is reported with).
  std::vector<adaptation::RunTracePoint> closedTrace() const;
  double energyWh() const { return energy_wh_; }
  // The run got under way (commanded to move, or kMinProgressM of path covered) at some time:
  // a run that never did is no run to keep.
  bool wasUnderWay() const { return n_ > 0 || completed_; }
  const RunLimits& limits() const { return limits_; }

 private:
  // The scores `now` where the run is (progress_m_), t_s after its start.
  adaptation::RunTracePoint tracePoint(const RunScores& now, double t_s) const;

  RunLimits limits_;
  double path_length_ = 1.0;
  double acc_sum_ = 0.0, dsa_sum_ = 0.0;
  long n_ = 0, dsa_n_ = 0;
  double energy_wh_ = 0.0, active_s_ = 0.0;
  double progress_m_ = 0.0;
  int failures_ = 0;
  bool completed_ = false;
  double next_trace_m_ = 0.0;
  nlohmann::json trace_ = nlohmann::json::array();
  std::vector<adaptation::RunTracePoint> points_;
  double first_time_s_ = std::numeric_limits<double>::quiet_NaN();
  double last_time_s_ = std::numeric_limits<double>::quiet_NaN();
  // Station adapter state.
  long long seen_cycles_ = 0;
  int failures_at_start_ = 0;
};

}  // namespace ebba::app
