// FixedVsAdaptive: the thesis' central comparison (chapter 7) as one experiment: fixed behaviors
// (the robot's default, its shipped presets, the library's best single behaviors) against the
// case-based and the model-based configurator on one track, each over N seeds, every run driven
// by the same Session::drive loop and scored by the same RunScorer (5.3.1).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adaptation/case_based_configurator.h"
#include "adaptation/prioritization.h"
#include "app/station/autonomous_mode.h"
#include "app/station/evaluation_pipeline.h"
#include "app/station/experiment_chart.h"
#include "app/station/experiment_harness.h"
#include "app/station/run_scorer.h"
#include "app/station/scenario.h"
#include "control/behavior.h"
#include "control/walking_controller.h"
#include "sim/world.h"

namespace ebba::app {

// What drives a run: a fixed behavior (default, preset, a library case) or a configurator.
enum class ExperimentKind { Default, Preset, Library, Cbr, Model };
const char* kindName(ExperimentKind k);
// Fixed behaviors compete for best_fixed; cbr and model are the adaptive modes.
inline bool isFixed(ExperimentKind k) {
  return k == ExperimentKind::Default || k == ExperimentKind::Preset ||
         k == ExperimentKind::Library;
}

struct ExperimentOptions {
  std::string robot, track, library;
  int seeds = 3;            // seeds 1..seeds, 1..100
  int jobs = 1;             // worker processes
  double max_time_s = 600;  // simulated time per run
  // The follower's top forward speed (m/s) of every run; unset, the robot's (robot.yaml
  // follower: max_velocity_x).
  std::optional<double> max_velocity;
  bool progress = true;  // one line per finished run on stderr
  // Library behaviors: the `screen_cases` most evaluated cases are run once (seed 1), the best
  // `keep_cases` of them for every seed.
  int screen_cases = 10;
  int keep_cases = 3;
  EvaluationOptions evaluation;  // every run's self-evaluation (perception)
  // Every run's walking controller: the options beyond the thesis (EDR inhibition rule, lift
  // guard) apply to the fixed behaviors and the configurators alike.
  control::ControllerOptions control;
  // Every run's physics; unset, the robot's own (sim::robotPhysics: robot.yaml `physics:`).
  std::optional<sim::PhysicsParams> physics;
  // The configurators' options, as `ebba run` takes them: the prioritization (Table 5.2 unless
  // given), and K of eq. 5.7, the case-based merge rule, the velocity source and the
  // model-based search's options (its optimizer, eq. 6.1 or 6.5, its wall-clock budget, ...).
  // The mode and learning are the experiment's own (each configurator in turn, nothing learned).
  adaptation::Prioritization prioritization = adaptation::Prioritization::preset("path_following");
  AutonomousOptions configurator;
  // Every run's follower hold in step cycles (fixed behaviors and configurators alike); unset,
  // the robot's (robot.yaml follower: hold_cycles).
  std::optional<double> follow_hold_cycles;
};

// One behavior or mode of the experiment (run once per seed).
struct ExperimentEntry {
  std::string name;
  ExperimentKind kind = ExperimentKind::Default;
  control::Behavior behavior;    // fixed kinds: the behavior applied for the whole run
  std::int32_t case_index = -1;  // library: its case in the case base
  std::int64_t evaluations = 0;  // library: its experiences
};

struct ExperimentRunResult {
  size_t entry = 0;  // index into entries()
  int seed = 1;
  bool ok = false;  // false: the run failed (error, diverged physics, a killed worker)
  std::string error;
  bool completed = false;
  int failures = 0;
  double traversal_time_s = 0.0;
  RunScores scores;
  nlohmann::json json() const;  // the fields of one run except name and kind
  static ExperimentRunResult fromJson(const nlohmann::json& j);
};

struct ExperimentOutcome {
  std::vector<ExperimentRunResult> runs;       // the runs of the summary, in entry, seed order
  std::vector<ExperimentRunResult> screening;  // library cases at seed 1 (selected or not)
  std::vector<size_t> selected;                // entries of the library kind kept
  size_t failed = 0;                           // runs that failed
  bool interrupted = false;
  double wall_s = 0.0;
};

class FixedVsAdaptive {
 public:
  // Loads the scenario, opens the library (WrongRobotError for another robot's), lists the
  // robot's presets (resources/behaviors/<robot>_*.yaml) and the library's most evaluated
  // cases. InputError for bad options, naming them.
  explicit FixedVsAdaptive(const ExperimentOptions& options);

  const ExperimentOptions& options() const { return options_; }
  const Scenario& scenario() const { return scenario_; }
  // The physics every run simulates at: the options' or the robot's own.
  sim::PhysicsParams physicsInUse() const {
    return options_.physics ? *options_.physics : sim::robotPhysics(*scenario_.robot);
  }
  // The follower's hold every run uses (step cycles): the options' or the robot's own.
  double followHoldInUse() const {
    return options_.follow_hold_cycles.value_or(scenario_.robot->follow_hold_cycles);
  }
  // The follower's top speed every run uses (m/s): the options' or the robot's own.
  double maxVelocityInUse() const {
    return options_.max_velocity.value_or(scenario_.robot->follow_max_velocity_x);
  }
  // Default, presets, the screened library cases, cbr, model, in that order.
  const std::vector<ExperimentEntry>& entries() const { return entries_; }
  bool libraryEmpty() const { return library_cases_ == 0; }
  size_t libraryCases() const { return library_cases_; }

  // One run in this process: a fresh Session, the entry's behavior or mode, following the path
  // until its end or max_time_s (the same loop and scorer as `ebba run`).
  ExperimentRunResult runOne(size_t entry, int seed) const;

  // Every run in `jobs` worker processes (one process per run, so no run sees another's state
  // and the results do not depend on `jobs`); stops cleanly on SIGINT/SIGTERM (interrupted).
  ExperimentOutcome run() const;
  // The same through `harness` (its workers, and its stored runs when it has a folder).
  ExperimentOutcome run(ExperimentHarness& harness) const;

  // summary.json and summary.md of an outcome (see README, `ebba experiment`).
  nlohmann::json summary(const ExperimentOutcome& o) const;
  std::string markdown(const ExperimentOutcome& o) const;
  // The overall score of every finished run, one box per behavior or mode (summary.png).
  ExperimentChart chart(const ExperimentOutcome& o) const;

 private:
  ExperimentOptions options_;
  Scenario scenario_;
  std::vector<ExperimentEntry> entries_;
  size_t library_cases_ = 0;  // cases in the library's case base
};

// The median of `v` (mean of the two middle values for an even count); NaN for none.
double median(std::vector<double> v);

}  // namespace ebba::app
