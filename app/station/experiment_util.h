// Shared pieces of the experiments (app/station/experiments*.cpp): number formatting for the
// reports, medians, the per-scale sizes, one autonomous traversal as a harness job (as `ebba run`
// does it) and the score columns of 5.3.1.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/station/autonomous_mode.h"
#include "app/station/experiment_chart.h"
#include "app/station/experiments.h"
#include "app/station/run_scorer.h"

namespace ebba::app::experiment_util {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Two and one decimals ('.' whatever the locale); "-" for a value that is not finite.
std::string fmt2(double v);
std::string fmt1(double v);

// Quantile q of sorted values (linear between order statistics); NaN for none.
double quantile(std::vector<double> v, double q);

// "61.2 [55.0, 70.1]": median and range.
std::string medianRange(const std::vector<double>& v);

// The smallest of 1, 2, 2.5, 5 x 10^k at or above v (v > 0): a round top for a chart's axis.
double niceCeil(double v);

// The repetitions: --seeds, else the scale's.
int seedsFor(const ExperimentRequest& r, int quick, int full);

// A track's name for titles: a shipped name as given, a file by its stem.
std::string trackTitle(const std::string& track);

// Simulated seconds per run: --max-time, else the experiment's own.
double maxTime(const ExperimentRequest& r, double experiments);

const char* scaleName(ExperimentScale s);

// InputError unless --library is given and exists.
void requireLibrary(const Experiment& e, const ExperimentRequest& r);

// ---- one autonomous traversal, as `ebba run` does it ----

// The case-based context exponent of a run over `library` when none is given: the library's
// (BehaviorLibrary::contextExponent), else 1 (eq. 5.2; also for no library).
double libraryContextExponent(const std::string& library);
// The robot's follower hold while nothing is kept (robot.yaml `follower: hold_cycles`).
double robotFollowHold(const std::string& robot);

// The walking controller an experiment's runs walk with (the defaults), as "controller" in a
// run's input where it is not keylessController() (app/station/station.h): a run stored before
// the default attitude gain went from 0.25 to 0 is run again, never taken for today's.
void addWalkingController(nlohmann::json& input);

struct AutonomousSpec {
  std::string robot, track, library;
  std::string mode = "cbr";  // cbr | model
  int k = 3;
  std::string prioritization = "path_following";
  int seed = 1;
  double max_time_s = 600.0;
  double max_velocity = 0.1;
  // The configurators' options that change a run's result, part of its stored input so that a
  // run stored with other ones is never taken for this one: the model-based performance model's
  // posterior (`ebba run --model-posterior`) and the case-based context exponent.
  std::string model_posterior = adaptation::toString(AutonomousOptions{}.model_posterior);
  std::optional<double> context_exponent;  // none: the library's (libraryContextExponent)
  // The case-based merge rule and the follower's hold (StationOptions::follow_hold_driving_cycles)
  // as `ebba run` has them by default; runs stored before they were inputs lack them and are run
  // again (they were scored with the earlier rules, README: Measured figures).
  std::string merge = adaptation::toString(AutonomousOptions{}.merge);
  std::optional<double> follow_hold_cycles;  // none: the robot's (robotFollowHold)

  // The input of a run; the context exponent resolved, so that a stored run is not taken for one
  // over a library whose exponent changed since.
  nlohmann::json json() const {
    nlohmann::json j = {
        {"robot", robot},
        {"track", track},
        {"library", library},
        {"mode", mode},
        {"k", k},
        {"prioritization", prioritization},
        {"seed", seed},
        {"max_time_s", max_time_s},
        {"max_velocity", max_velocity},
        {"model_posterior", model_posterior},
        {"context_exponent",
         context_exponent ? *context_exponent : libraryContextExponent(library)},
        {"merge", merge},
        {"follow_hold_cycles", follow_hold_cycles ? *follow_hold_cycles : robotFollowHold(robot)}};
    addWalkingController(j);
    return j;
  }
  static AutonomousSpec fromJson(const nlohmann::json& j) {
    AutonomousSpec s;
    s.robot = j.at("robot").get<std::string>();
    s.track = j.at("track").get<std::string>();
    s.library = j.at("library").get<std::string>();
    s.mode = j.at("mode").get<std::string>();
    s.k = j.at("k").get<int>();
    s.prioritization = j.at("prioritization").get<std::string>();
    s.seed = j.at("seed").get<int>();
    s.max_time_s = j.at("max_time_s").get<double>();
    s.max_velocity = j.at("max_velocity").get<double>();
    s.model_posterior = j.at("model_posterior").get<std::string>();
    s.context_exponent = j.at("context_exponent").get<double>();
    s.merge = j.at("merge").get<std::string>();
    s.follow_hold_cycles = j.at("follow_hold_cycles").get<double>();
    return s;
  }
};

// Follows the track's path with a configurator until its end or max_time_s: the options of
// `ebba run` (a failure sets the robot back to the path, 5.3.1; nothing stored, nothing learned).
// The result: completed, failures, traversal_time_s, scores and score_trace (every 0.5 m: s_m,
// t_s and the four scores).
nlohmann::json runAutonomous(const nlohmann::json& input);

// One line of progress for runAutonomous's result.
std::string autonomousSummary(const nlohmann::json& r);

// "a-b-seedN": a job key.
std::string keyOf(const std::string& a, int b, int seed);

// The score columns of one run under one normalization.
struct ScoreSet {
  std::vector<double> accuracy, efficiency, stability, overall;
  std::vector<double> wh_per_m, dsa;  // the features behind efficiency and stability
  int completed = 0, failures = 0, runs = 0;
  void add(const RunScores& s) {
    wh_per_m.push_back(s.wh_per_m);
    dsa.push_back(s.mean_dsa_deg);
    accuracy.push_back(s.accuracy);
    efficiency.push_back(s.efficiency);
    stability.push_back(s.stability);
    overall.push_back(s.overall);
    completed += s.completed ? 1 : 0;
    failures += s.failures;
    ++runs;
  }
};

// The report of an interrupted experiment: none is written (the runs stored so far are kept).
ExperimentReport interruptedReport();

// One category of a chart of the four scores of 5.3.1 (the series made on first use).
void addScores(ExperimentChart& chart, const std::string& category, const ScoreSet& s);

// The four scores of 5.3.1 as CSV cells.
void csvScores(std::vector<std::string>& row, const RunScores& s);

// The CSV cells of an autonomous run's result after its parameters (ok, completed, failures,
// time_s and the four scores), and its scores; a failed run gets ok = 0 alone, is counted in
// the report, and has none.
std::optional<RunScores> resultCells(const nlohmann::json& res, std::vector<std::string>& row,
                                     ExperimentReport& rep);

// A run that learns into a copy of a library (training runs, learning sessions): the copy is
// made as OUT.tmp, the run stores into path(), and commit() renames it to OUT once the run's
// library is closed, so that OUT is there whole or not at all and the source never changes.
class LibraryCopy {
 public:
  LibraryCopy(const std::string& source, const std::string& out);
  const std::string& path() const { return tmp_; }
  void commit();

 private:
  std::string out_, tmp_;
};

// InputError unless `path` exists: a library an earlier run of the experiment made (a stored run
// whose library was removed: remove that run's file under NAME.runs/ to make it again).
void requireMadeLibrary(const std::string& path);

// Removes a library file and SQLite's companions (-wal, -shm, -journal).
void removeLibraryFiles(const std::string& path);

// The experiments beside those of experiments.cpp, for the registry.
const Experiment& regressionExperiment();
const Experiment& cbrVsModelExperiment();
const Experiment& learningExperiment();
const Experiment& operatorsExperiment();

}  // namespace ebba::app::experiment_util
