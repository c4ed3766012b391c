#include "app/station/experiment_util.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>

#include "adaptation/case_base.h"
#include "adaptation/knowledge_base.h"
#include "adaptation/prioritization.h"
#include "app/station/session.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "core/robot_description.h"

namespace ebba::app::experiment_util {

void addWalkingController(nlohmann::json& input) {
  const nlohmann::json c = controllerKey(control::ControllerOptions{});
  if (!c.is_null()) input["controller"] = c;
}

std::string fmt2(double v) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string fmt1(double v) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

double quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

std::string medianRange(const std::vector<double>& v) {
  if (v.empty()) return "-";
  return fmt1(quantile(v, 0.5)) + " [" + fmt1(quantile(v, 0.0)) + ", " + fmt1(quantile(v, 1.0)) +
         "]";
}

double niceCeil(double v) {
  if (!(v > 0.0) || !std::isfinite(v)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * p >= v * (1.0 - 1e-12)) return m * p;
  }
  return 10.0 * p;
}

int seedsFor(const ExperimentRequest& r, int quick, int full) {
  if (r.seeds > 0) return r.seeds;
  return r.scale == ExperimentScale::Quick ? quick : full;
}

std::string trackTitle(const std::string& track) {
  const bool file = track.find('/') != std::string::npos ||
                    (track.size() > 5 && track.compare(track.size() - 5, 5, ".yaml") == 0);
  return file ? std::filesystem::path(track).stem().string() : track;
}

double maxTime(const ExperimentRequest& r, double experiments) {
  return r.max_time_s > 0.0 ? r.max_time_s : experiments;
}

const char* scaleName(ExperimentScale s) {
  return s == ExperimentScale::Quick ? "quick" : "full";
}

void requireLibrary(const Experiment& e, const ExperimentRequest& r) {
  if (r.library.empty()) {
    throw InputError(std::string("experiment run ") + e.name() +
                     ": --library: the knowledge base its configurators draw on is required");
  }
  if (!std::filesystem::exists(r.library)) {
    throw InputError(r.library, 0, "--library: no such file");
  }
}

double robotFollowHold(const std::string& robot) {
  // Read once per robot and process: an experiment asks for every one of its runs.
  static std::mutex mutex;
  static std::map<std::string, double> holds;
  std::lock_guard<std::mutex> lock(mutex);
  const auto it = holds.find(robot);
  if (it != holds.end()) return it->second;
  const double h = loadRobotDescription(resolveRobotDir(robot)).follow_hold_cycles;
  holds.emplace(robot, h);
  return h;
}

double libraryContextExponent(const std::string& library) {
  if (library.empty()) return adaptation::kEq52ContextExponent;
  return adaptation::BehaviorLibrary::open(library).effectiveContextExponent();
}

nlohmann::json runAutonomous(const nlohmann::json& input) {
  const AutonomousSpec a = AutonomousSpec::fromJson(input);
  const Scenario sc = loadScenario(a.robot, a.track);
  SessionOptions so;
  so.station.sim.seed = static_cast<std::uint64_t>(a.seed);
  so.station.follow_max_velocity_x = a.max_velocity;
  so.library = a.library;
  so.create_library = false;
  so.store_runs = false;
  so.recording = false;
  so.autonomous.learn = false;
  so.autonomous.k = a.k;
  so.autonomous.context_exponent = a.context_exponent;
  so.autonomous.merge = adaptation::parseMergeRule(a.merge, "experiment: merge");
  // The stored input always names the hold (the robot's, resolved when the run was made), so the
  // run walks at the hold it is stored under even if the robot's robot.yaml changes later.
  so.station.follow_hold_driving_cycles = a.follow_hold_cycles;
  so.autonomous.model_posterior =
      adaptation::parseSogprPosterior(a.model_posterior, "experiment: model_posterior");
  so.prioritization = adaptation::Prioritization::preset(a.prioritization);
  so.mode = a.mode == "model" ? Mode::ModelBased : Mode::CaseBased;
  Session session(sc, so);
  session.apply(command::FollowPath{true});
  const Session::DriveResult res = session.drive(a.max_time_s, true);
  if (res.diverged) {
    return {{"error",
             "the physics diverged at t = " + std::to_string(session.station().time()) + " s"}};
  }
  const RunScores s = session.scorer().scores();
  // The scores along the course (fig 5.5), every 0.5 m of path.
  nlohmann::json trace = nlohmann::json::array();
  for (const auto& row : session.scorer().trace()) {
    nlohmann::json t;
    for (const char* k : {"s_m", "t_s", "accuracy", "efficiency", "stability", "overall"}) {
      t[k] = std::round(row.at(k).get<double>() * 1000.0) / 1000.0;
    }
    trace.push_back(t);
  }
  return {{"completed", s.completed},
          {"failures", s.failures},
          {"traversal_time_s", session.station().time()},
          {"scores", s.json()},
          {"score_trace", trace}};
}

std::string autonomousSummary(const nlohmann::json& r) {
  const auto& s = r.at("scores");
  return "overall " + fmt1(s.at("overall").get<double>()) + " %, " +
         (r.at("completed").get<bool>() ? "completed" : "not completed") + ", " +
         std::to_string(r.at("failures").get<int>()) + " failures, " +
         fmt1(r.at("traversal_time_s").get<double>()) + " s";
}

std::string keyOf(const std::string& a, int b, int seed) {
  return a + "-" + std::to_string(b) + "-seed" + std::to_string(seed);
}

void addScores(ExperimentChart& chart, const std::string& category, const ScoreSet& s) {
  if (chart.series.empty()) {
    chart.y_label = "score (%)";
    for (const char* n : {"accuracy", "efficiency", "stability", "overall"}) {
      chart.series.push_back({n, {}});
    }
  }
  chart.categories.push_back(category);
  const std::vector<double>* v[] = {&s.accuracy, &s.efficiency, &s.stability, &s.overall};
  for (size_t i = 0; i < 4; ++i) chart.series[i].values.push_back(*v[i]);
}

void csvScores(std::vector<std::string>& row, const RunScores& s) {
  for (double v : {s.accuracy, s.efficiency, s.stability, s.overall}) row.push_back(fmt1(v));
}

std::optional<RunScores> resultCells(const nlohmann::json& res, std::vector<std::string>& row,
                                     ExperimentReport& rep) {
  if (res.contains("error")) {
    ++rep.failed;
    row.push_back("0");
    return std::nullopt;
  }
  const RunScores s = RunScores::fromJson(res.at("scores"));
  row.insert(row.end(), {"1", s.completed ? "1" : "0", std::to_string(s.failures),
                         fmt1(res.at("traversal_time_s").get<double>())});
  csvScores(row, s);
  return s;
}

ExperimentReport interruptedReport() {
  ExperimentReport rep;
  rep.interrupted = true;
  return rep;
}

void removeLibraryFiles(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    std::filesystem::remove(path + suffix, ec);
  }
}

void requireMadeLibrary(const std::string& path) {
  if (std::filesystem::exists(path)) return;
  throw InputError(path, 0,
                   "the library is missing (an earlier run of the experiment made it: remove that "
                   "run's file under NAME.runs/ to make it again)");
}

LibraryCopy::LibraryCopy(const std::string& source, const std::string& out)
    : out_(out), tmp_(out + ".tmp") {
  requireMadeLibrary(source);
  removeLibraryFiles(tmp_);
  std::error_code ec;
  std::filesystem::copy_file(source, tmp_, ec);
  if (ec) throw InputError(tmp_, 0, "cannot copy " + source + ": " + ec.message());
}

void LibraryCopy::commit() {
  removeLibraryFiles(out_);
  std::error_code ec;
  std::filesystem::rename(tmp_, out_, ec);
  if (ec) throw InputError(out_, 0, "cannot rename " + tmp_ + ": " + ec.message());
}

}  // namespace ebba::app::experiment_util
