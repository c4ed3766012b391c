#include "app/station/experiment.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#include "adaptation/case_base.h"
#include "adaptation/knowledge_base.h"
#include "app/station/configurator_options.h"
#include "app/station/experiment_util.h"
#include "app/station/session.h"
#include "core/input_error.h"
#include "core/number_text.h"
#include "core/resources.h"

namespace ebba::app {

namespace {

double finiteOr(double v) {
  return std::isfinite(v) ? v : 0.0;
}

// A prioritization as the runs' inputs and the summary keep it: its name (a preset's or the
// file it came from) and every weight by feature name.
nlohmann::json prioritizationJson(const adaptation::Prioritization& p) {
  nlohmann::json w = nlohmann::json::object(), wz = nlohmann::json::object();
  for (int i = 0; i < adaptation::kPerformanceSize; ++i) {
    w[adaptation::performanceInfo()[i].name] = p.w[i];
  }
  for (int i = 0; i < adaptation::kContextSize; ++i) {
    wz[adaptation::contextInfo()[i].name] = p.w_z[i];
  }
  return {{"name", p.name}, {"w", w}, {"w_z", wz}};
}

}  // namespace

const char* kindName(ExperimentKind k) {
  switch (k) {
    case ExperimentKind::Default:
      return "default";
    case ExperimentKind::Preset:
      return "preset";
    case ExperimentKind::Library:
      return "library";
    case ExperimentKind::Cbr:
      return "cbr";
    case ExperimentKind::Model:
      return "model";
  }
  return "?";
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json ExperimentRunResult::json() const {
  nlohmann::json j = {{"seed", seed},
                      {"completed", completed},
                      {"failures", failures},
                      {"traversal_time_s", traversal_time_s},
                      {"scores",
                       {{"accuracy", scores.accuracy},
                        {"efficiency", scores.efficiency},
                        {"stability", scores.stability},
                        {"failures", scores.failures},
                        {"completed", scores.completed},
                        {"overall", scores.overall}}}};
  if (!ok) j["error"] = error;
  return j;
}

ExperimentRunResult ExperimentRunResult::fromJson(const nlohmann::json& j) {
  ExperimentRunResult r;
  r.ok = !j.contains("error");
  if (!r.ok) r.error = j.at("error").get<std::string>();
  // A killed worker's result is its error alone.
  if (!j.contains("scores")) return r;
  r.seed = j.at("seed").get<int>();
  r.completed = j.at("completed").get<bool>();
  r.failures = j.at("failures").get<int>();
  r.traversal_time_s = j.at("traversal_time_s").get<double>();
  const nlohmann::json& s = j.at("scores");
  r.scores.accuracy = s.at("accuracy").get<double>();
  r.scores.efficiency = s.at("efficiency").get<double>();
  r.scores.stability = s.at("stability").get<double>();
  r.scores.failures = s.at("failures").get<int>();
  r.scores.completed = s.at("completed").get<bool>();
  r.scores.overall = s.at("overall").get<double>();
  return r;
}

FixedVsAdaptive::FixedVsAdaptive(const ExperimentOptions& options) : options_(options) {
  const std::string cmd = "experiment fixed-vs-adaptive: ";
  if (options_.seeds < 1 || options_.seeds > 100) throw InputError(cmd + "--seeds must be 1..100");
  if (options_.jobs < 1 || options_.jobs > 256) throw InputError(cmd + "--jobs must be 1..256");
  if (!(options_.max_time_s > 0.0) || options_.max_time_s > 86400.0) {
    throw InputError(cmd + "--max-time must be in (0, 86400] s");
  }
  scenario_ = loadScenario(options_.robot, options_.track);
  const std::string robot = scenario_.robot->name;
  if (options_.library.empty()) throw InputError(cmd + "--library: no file given");
  if (!std::filesystem::exists(options_.library)) {
    throw InputError(options_.library, 0, "--library: no such file");
  }

  // The library's cases (thesis 5.1: one case per behavior) with how often each was evaluated,
  // from the setup the configurators use. Opened and closed here: no SQLite connection may
  // cross the workers' fork.
  std::vector<ExperimentEntry> library;
  {
    const adaptation::BehaviorLibrary lib =
        adaptation::BehaviorLibrary::open(options_.library, robot);
    adaptation::ExperienceFilter f;
    f.setup = AutonomousOptions{}.setup;
    const adaptation::CaseBase cb = adaptation::CaseBase::build(lib.config(), lib.experiences(f),
                                                                adaptation::CaseBaseOptions{});
    library_cases_ = cb.caseCount();
    std::vector<std::int32_t> order(cb.caseCount());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::int32_t>(i);
    // The most evaluated first; equal counts keep the order the cases were retained in.
    std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
      return cb.at(a).evaluations > cb.at(b).evaluations;
    });
    if (order.size() > static_cast<size_t>(options_.screen_cases)) {
      order.resize(static_cast<size_t>(options_.screen_cases));
    }
    for (std::int32_t i : order) {
      ExperimentEntry e;
      e.kind = ExperimentKind::Library;
      e.case_index = i;
      e.evaluations = cb.at(i).evaluations;
      e.behavior = cb.at(i).b;
      e.name = "case " + std::to_string(i);
      library.push_back(std::move(e));
    }
  }

  // The robot's behavior schema (defaults, limits, presets), as its controller has it.
  const control::BehaviorSchema schema = control::BehaviorSchema::fromRobot(*scenario_.robot);
  ExperimentEntry def;
  def.name = "default";
  def.kind = ExperimentKind::Default;
  def.behavior = schema.defaults();
  entries_.push_back(def);

  std::vector<std::filesystem::path> presets;
  const std::filesystem::path dir = std::filesystem::path(resourceRoot()) / "behaviors";
  std::error_code ec;
  for (const auto& it : std::filesystem::directory_iterator(dir, ec)) {
    const std::string file = it.path().filename().string();
    if (it.path().extension() == ".yaml" && file.rfind(robot + "_", 0) == 0) {
      presets.push_back(it.path());
    }
  }
  std::sort(presets.begin(), presets.end());
  for (const auto& p : presets) {
    ExperimentEntry e;
    e.name = p.stem().string();
    e.kind = ExperimentKind::Preset;
    e.behavior = schema.loadPreset(p.string());
    entries_.push_back(std::move(e));
  }
  for (auto& e : library) {
    e.behavior = schema.clamp(e.behavior);
    entries_.push_back(std::move(e));
  }
  ExperimentEntry cbr;
  cbr.name = "cbr";
  cbr.kind = ExperimentKind::Cbr;
  entries_.push_back(cbr);
  ExperimentEntry model;
  model.name = "model";
  model.kind = ExperimentKind::Model;
  entries_.push_back(model);
}

ExperimentRunResult FixedVsAdaptive::runOne(size_t index, int seed) const {
  const ExperimentEntry& entry = entries_.at(index);
  ExperimentRunResult r;
  r.entry = index;
  r.seed = seed;
  // The options of `ebba run` for every kind, so that the scores compare: a failure sets the
  // robot back to the path (5.3.1), runs are not stored in the library, nothing is learned.
  SessionOptions so;
  so.station.sim.seed = static_cast<std::uint64_t>(seed);
  so.station.follow_max_velocity_x = maxVelocityInUse();
  so.station.evaluation = options_.evaluation;
  so.station.control = options_.control;
  so.station.sim.physics = options_.physics;
  so.station.follow_hold_driving_cycles = options_.follow_hold_cycles;
  so.create_library = false;
  so.store_runs = false;
  so.recording = false;
  if (!isFixed(entry.kind)) {
    so.library = options_.library;
    so.mode = entry.kind == ExperimentKind::Cbr ? Mode::CaseBased : Mode::ModelBased;
    so.prioritization = options_.prioritization;
    so.autonomous = options_.configurator;
  }
  so.autonomous.learn = false;
  Session session(scenario_, so);
  Station& station = session.station();
  if (isFixed(entry.kind)) {
    // As `ebba walk --behavior`: applied at once, no blend for the first step.
    station.controller().setBehaviorImmediately(entry.behavior);
    session.apply(command::SetBehavior{entry.behavior});
  }
  session.apply(command::FollowPath{true});
  const Session::DriveResult res = session.drive(options_.max_time_s, true);
  const RunScores s = session.scorer().scores();
  r.scores = s;
  r.completed = s.completed;
  r.failures = s.failures;
  r.traversal_time_s = station.time();
  r.ok = !res.diverged;
  if (res.diverged) {
    r.error = "the physics diverged at t = " + std::to_string(station.time()) + " s";
  }
  return r;
}

ExperimentOutcome FixedVsAdaptive::run() const {
  HarnessOptions ho;
  ho.name = "experiment";
  ho.jobs = options_.jobs;
  ho.progress = options_.progress;
  ExperimentHarness h(ho);  // in memory: this form writes only its summary
  return run(h);
}

ExperimentOutcome FixedVsAdaptive::run(ExperimentHarness& h) const {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const int N = options_.seeds;
  ExperimentOutcome out;
  // The key names the track (one harness may hold several courses); the input holds every
  // option the run depends on, so that a stored run of another library, course or limit is
  // never taken for this one's.
  std::string track = std::filesystem::path(options_.track).stem().string();
  for (char& c : track) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  const AutonomousOptions& conf = options_.configurator;
  const double context_exponent =
      conf.context_exponent.value_or(experiment_util::libraryContextExponent(options_.library));
  // The controller joins the runs' inputs only where it is not the one walked before its
  // options existed (controllerKey), so that runs stored then stay valid.
  const nlohmann::json controller = controllerKey(options_.control);
  // The physics likewise, where they are not the defaults (the robot's own or the options').
  const nlohmann::json physics = physicsJson(physicsInUse());
  const bool defaultPhysics = physics == physicsJson(sim::PhysicsParams{});
  const nlohmann::json prioritization = prioritizationJson(options_.prioritization);
  const bool defaultPrioritization =
      prioritization == prioritizationJson(adaptation::Prioritization::preset("path_following"));
  auto job = [&](size_t e, int seed) {
    ExperimentJob j{track + "-e" + std::to_string(e) + "-seed" + std::to_string(seed),
                    {{"entry", e},
                     {"name", entries_[e].name},
                     {"kind", kindName(entries_[e].kind)},
                     {"seed", seed},
                     {"robot", options_.robot},
                     {"track", options_.track},
                     {"library", options_.library},
                     {"max_time_s", options_.max_time_s},
                     {"max_velocity", maxVelocityInUse()},
                     {"perception", perceptionName(options_.evaluation.perception)},
                     {"perception_pose", perceptionPoseName(options_.evaluation.perception_pose)},
                     // The configurators' defaults that runOne() uses (AutonomousOptions).
                     {"model_posterior", adaptation::toString(conf.model_posterior)},
                     {"context_exponent", context_exponent},
                     // The merge rule and the follower's hold runOne() uses; runs stored
                     // before they were inputs were scored with the earlier rules.
                     {"merge", adaptation::toString(conf.merge)},
                     {"follow_hold_cycles", followHoldInUse()}},
                    std::string(kindName(entries_[e].kind)) + " " + entries_[e].name + " seed " +
                        std::to_string(seed)};
    // The configurators' prioritization, K and their other options where they are not `ebba
    // run`'s defaults, so that runs stored before they were options stay valid; a fixed
    // behavior depends on none of them.
    if (!isFixed(entries_[e].kind)) {
      if (!defaultPrioritization) j.input["prioritization"] = prioritization;
      const nlohmann::json given = configuratorJson(conf);
      const nlohmann::json defaults = configuratorJson(AutonomousOptions{});
      for (const auto& [name, value] : given.items()) {
        // merge and model_posterior are keyed above; the context exponent as used.
        if (name == "merge" || name == "model_posterior" || name == "context_exponent") continue;
        if (value != defaults.at(name)) j.input[name] = value;
      }
    }
    if (!controller.is_null()) j.input["controller"] = controller;
    if (!defaultPhysics) j.input["physics"] = physics;
    return j;
  };
  auto runner = [this](const nlohmann::json& in) {
    return runOne(in.at("entry").get<size_t>(), in.at("seed").get<int>()).json();
  };
  auto progress = [](const nlohmann::json& j) {
    char b[160];
    std::snprintf(b, sizeof b, "overall %.1f %%, %s, %d failures, %.1f s simulated",
                  j.at("scores").at("overall").get<double>(),
                  j.at("completed").get<bool>() ? "completed" : "not completed",
                  j.at("failures").get<int>(), j.at("traversal_time_s").get<double>());
    return std::string(b);
  };
  // Stage 1: the library's cases at seed 1 (their result decides which run on) and every other
  // entry at every seed; stage 2: the best library cases at the other seeds.
  std::vector<ExperimentJob> stage1;
  for (size_t e = 0; e < entries_.size(); ++e) {
    if (entries_[e].kind == ExperimentKind::Library) {
      stage1.push_back(job(e, 1));
    } else {
      for (int s = 1; s <= N; ++s) stage1.push_back(job(e, s));
    }
  }
  auto results = h.run(stage1, runner, progress);
  auto resultOf = [&](size_t e, int seed) {
    ExperimentRunResult r = ExperimentRunResult::fromJson(results.at(job(e, seed).key));
    r.entry = e;
    r.seed = seed;
    return r;
  };
  if (h.interrupted()) {
    out.interrupted = true;
    return out;
  }
  // Selection: the best by overall score at seed 1, ties to the more evaluated case (entry
  // order).
  std::vector<size_t> ok;
  for (size_t e = 0; e < entries_.size(); ++e) {
    if (entries_[e].kind != ExperimentKind::Library) continue;
    out.screening.push_back(resultOf(e, 1));
    if (out.screening.back().ok) ok.push_back(e);
  }
  std::stable_sort(ok.begin(), ok.end(), [&](size_t a, size_t b) {
    return resultOf(a, 1).scores.overall > resultOf(b, 1).scores.overall;
  });
  if (ok.size() > static_cast<size_t>(options_.keep_cases)) ok.resize(options_.keep_cases);
  std::sort(ok.begin(), ok.end());
  out.selected = ok;
  std::vector<ExperimentJob> stage2;
  for (size_t e : ok) {
    for (int s = 2; s <= N; ++s) stage2.push_back(job(e, s));
  }
  const auto more = h.run(stage2, runner, progress);
  if (h.interrupted()) {
    out.interrupted = true;
    return out;
  }
  results.insert(more.begin(), more.end());
  for (size_t e = 0; e < entries_.size(); ++e) {
    const bool inSummary =
        entries_[e].kind != ExperimentKind::Library || std::count(ok.begin(), ok.end(), e) > 0;
    if (!inSummary) continue;
    for (int s = 1; s <= N; ++s) {
      out.runs.push_back(resultOf(e, s));
      if (!out.runs.back().ok) ++out.failed;
    }
  }
  for (const auto& r : out.screening) {
    if (!r.ok && std::count(ok.begin(), ok.end(), r.entry) == 0) ++out.failed;
  }
  out.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

namespace {

// The per-behavior statistics of the summary.
struct Group {
  size_t entry = 0;
  std::vector<double> overall, time;
  std::vector<double> accuracy, efficiency, stability;  // the parts of overall (5.3.1)
  int completed = 0, failures = 0, failed = 0;
  double overall_median() const { return median(overall); }
  bool completedAll(int seeds) const { return completed == seeds; }
};

std::vector<Group> groups(const ExperimentOutcome& o) {
  std::vector<Group> g;
  std::map<size_t, size_t> at;
  for (const auto& r : o.runs) {
    if (!at.count(r.entry)) {
      at[r.entry] = g.size();
      g.push_back({});
      g.back().entry = r.entry;
    }
    Group& x = g[at[r.entry]];
    if (!r.ok) {
      ++x.failed;
      continue;
    }
    x.overall.push_back(r.scores.overall);
    x.accuracy.push_back(r.scores.accuracy);
    x.efficiency.push_back(r.scores.efficiency);
    x.stability.push_back(r.scores.stability);
    x.time.push_back(r.traversal_time_s);
    x.completed += r.completed ? 1 : 0;
    x.failures += r.failures;
  }
  return g;
}

nlohmann::json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The medians of the scores the overall one is made of: where a lead comes from.
nlohmann::json scoresMedian(const Group& g) {
  return {{"accuracy", numberOrNull(median(g.accuracy))},
          {"efficiency", numberOrNull(median(g.efficiency))},
          {"stability", numberOrNull(median(g.stability))}};
}

}  // namespace

nlohmann::json FixedVsAdaptive::summary(const ExperimentOutcome& o) const {
  nlohmann::json runs = nlohmann::json::array(), failed = nlohmann::json::array();
  for (const auto& r : o.runs) {
    nlohmann::json j = r.json();
    j["name"] = entries_[r.entry].name;
    j["kind"] = kindName(entries_[r.entry].kind);
    (r.ok ? runs : failed).push_back(std::move(j));
  }
  nlohmann::json screening = nlohmann::json::array();
  for (const auto& r : o.screening) {
    const ExperimentEntry& e = entries_[r.entry];
    nlohmann::json behavior;
    for (int i = 0; i < control::kBehaviorSize; ++i) {
      behavior[control::paramInfo()[i].name] = e.behavior[i];
    }
    screening.push_back(
        {{"name", e.name},
         {"case", e.case_index},
         {"evaluations", e.evaluations},
         {"overall", r.ok ? nlohmann::json(r.scores.overall) : nlohmann::json(nullptr)},
         {"completed", r.completed},
         {"selected", std::count(o.selected.begin(), o.selected.end(), r.entry) > 0},
         {"behavior", behavior}});
  }
  const std::vector<Group> gs = groups(o);
  const Group* best = nullptr;
  for (const Group& g : gs) {
    if (!isFixed(entries_[g.entry].kind) || g.overall.empty()) continue;
    // Highest median overall; a tie goes to the one that completed every seed, then to the
    // earlier entry (default, presets, library).
    if (!best || g.overall_median() > best->overall_median() ||
        (g.overall_median() == best->overall_median() && g.completedAll(options_.seeds) &&
         !best->completedAll(options_.seeds))) {
      best = &g;
    }
  }
  nlohmann::json j = {{"robot", scenario_.robot->name},
                      {"track", scenario_.track->name},
                      {"library", options_.library},
                      {"seeds", options_.seeds},
                      {"max_time_s", options_.max_time_s},
                      {"library_cases", library_cases_},
                      {"runs", runs},
                      {"failed_runs", failed},
                      {"library_screening", screening},
                      {"controller", controllerJson(options_.control)},
                      {"physics", physicsJson(physicsInUse())},
                      {"prioritization", prioritizationJson(options_.prioritization)},
                      {"k", options_.configurator.k},
                      {"merge", adaptation::toString(options_.configurator.merge)},
                      {"configurator", configuratorJson(options_.configurator)},
                      {"follow_hold_cycles", followHoldInUse()},
                      {"max_velocity", maxVelocityInUse()}};
  j["best_fixed"] = best ? nlohmann::json{{"name", entries_[best->entry].name},
                                          {"kind", kindName(entries_[best->entry].kind)},
                                          {"overall_median", best->overall_median()},
                                          {"scores_median", scoresMedian(*best)},
                                          {"completed_all", best->completedAll(options_.seeds)}}
                         : nlohmann::json(nullptr);
  for (const Group& g : gs) {
    const ExperimentKind k = entries_[g.entry].kind;
    if (isFixed(k)) continue;
    j[kindName(k)] = {{"overall_median", numberOrNull(g.overall_median())},
                      {"scores_median", scoresMedian(g)},
                      {"completed_all", g.completedAll(options_.seeds)},
                      {"failures_total", g.failures}};
  }
  return j;
}

std::string FixedVsAdaptive::markdown(const ExperimentOutcome& o) const {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  char buf[512];
  const int N = options_.seeds;
  s << "# Fixed vs adaptive: " << scenario_.robot->name << " on " << scenario_.track->name
    << "\n\n";
  s << "Seeds 1.." << N << ", at most " << options_.max_time_s << " s simulated per run; library "
    << options_.library << " (" << library_cases_ << " cases). Configurators: prioritization "
    << options_.prioritization.name << ", K " << options_.configurator.k << ", merge "
    << adaptation::toString(options_.configurator.merge)
    << configuratorDifferences(options_.configurator) << "; the follower holds each command "
    << followHoldInUse() << " step cycles, at up to " << maxVelocityInUse()
    << " m/s. Scores: thesis 5.3.1 (overall in %).\n\n";
  s << "| kind | name | median overall | [min, max] | accuracy | efficiency | stability | "
       "completed | failures | median time (s) |\n";
  s << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Group& g : groups(o)) {
    const ExperimentEntry& e = entries_[g.entry];
    if (g.overall.empty()) {
      std::snprintf(buf, sizeof buf, "| %s | %s | - | - | - | - | - | 0/%d | - | - |\n",
                    kindName(e.kind), e.name.c_str(), N);
    } else {
      std::snprintf(buf, sizeof buf,
                    "| %s | %s | %.1f | [%.1f, %.1f] | %.1f | %.1f | %.1f | %d/%d | %d | %.1f |\n",
                    kindName(e.kind), e.name.c_str(), g.overall_median(),
                    *std::min_element(g.overall.begin(), g.overall.end()),
                    *std::max_element(g.overall.begin(), g.overall.end()), median(g.accuracy),
                    median(g.efficiency), median(g.stability), g.completed, N, g.failures,
                    finiteOr(median(g.time)));
    }
    s << buf;
  }
  s << "\n";
  const nlohmann::json j = summary(o);
  if (!j["best_fixed"].is_null()) {
    std::snprintf(buf, sizeof buf, "Best fixed: %s (%s), median overall %.1f %%%s.\n",
                  j["best_fixed"]["name"].get<std::string>().c_str(),
                  j["best_fixed"]["kind"].get<std::string>().c_str(),
                  j["best_fixed"]["overall_median"].get<double>(),
                  j["best_fixed"]["completed_all"].get<bool>() ? ", completed every seed" : "");
    s << buf;
    for (const char* mode : {"cbr", "model"}) {
      if (!j.contains(mode) || j[mode]["overall_median"].is_null()) continue;
      const double m = j[mode]["overall_median"].get<double>();
      const nlohmann::json& a = j[mode]["scores_median"];
      const nlohmann::json& b = j["best_fixed"]["scores_median"];
      // The medians of the parts against the best fixed behavior's (the medians of the parts do
      // not add up to the median of overall, but they say where a lead comes from).
      std::string parts;
      for (const char* score : {"accuracy", "efficiency", "stability"}) {
        if (!a[score].is_number() || !b[score].is_number()) continue;
        char p[64];
        std::snprintf(p, sizeof p, "%s%s %+.1f", parts.empty() ? "" : ", ", score,
                      a[score].get<double>() - b[score].get<double>());
        parts += p;
      }
      std::snprintf(
          buf, sizeof buf, "%s: median overall %.1f %% (%+.1f points against it%s%s)%s.\n", mode, m,
          m - j["best_fixed"]["overall_median"].get<double>(), parts.empty() ? "" : "; median ",
          parts.c_str(), j[mode]["completed_all"].get<bool>() ? ", completed every seed" : "");
      s << buf;
    }
    s << "\n";
  }
  if (library_cases_ == 0) {
    s << "The library holds no case for " << scenario_.robot->name
      << ": the library kind is absent, and cbr falls back to the robot's defaults.\n";
  } else {
    s << "Library: the " << o.screening.size() << " most evaluated of " << library_cases_
      << " cases ran at seed 1; the best " << o.selected.size()
      << " by overall score ran at every seed.\n\n";
    // What the cases are: the parameters where each differs from the robot's defaults.
    const control::Behavior def = entries_.front().behavior;
    s << "| case | evaluations | overall at seed 1 | kept | differs from the default in |\n";
    s << "|---|---|---|---|---|\n";
    for (const auto& r : o.screening) {
      const ExperimentEntry& e = entries_[r.entry];
      std::string diff;
      for (int i = 0; i < control::kBehaviorSize; ++i) {
        if (std::abs(e.behavior[i] - def[i]) < 1e-9) continue;
        std::snprintf(buf, sizeof buf, "%s%s %.3g", diff.empty() ? "" : ", ",
                      control::paramInfo()[i].name, e.behavior[i]);
        diff += buf;
      }
      const bool kept = std::count(o.selected.begin(), o.selected.end(), r.entry) > 0;
      if (r.ok) {
        std::snprintf(buf, sizeof buf, "| %s | %lld | %.1f | %s | %s |\n", e.name.c_str(),
                      static_cast<long long>(e.evaluations), r.scores.overall, kept ? "yes" : "no",
                      diff.empty() ? "-" : diff.c_str());
      } else {
        std::snprintf(buf, sizeof buf, "| %s | %lld | failed | no | %s |\n", e.name.c_str(),
                      static_cast<long long>(e.evaluations), diff.empty() ? "-" : diff.c_str());
      }
      s << buf;
    }
  }
  if (o.failed > 0) s << o.failed << " runs failed (see failed_runs in summary.json).\n";
  return s.str();
}

ExperimentChart FixedVsAdaptive::chart(const ExperimentOutcome& o) const {
  ExperimentChart c;
  c.title = "Overall score per behavior and mode: " + scenario_.robot->name + " on " +
            scenario_.track->name;
  c.y_label = "overall score (%)";
  c.x_label = "behavior or mode";
  c.series.push_back({"overall", {}});
  std::map<size_t, size_t> col;
  for (const auto& run : o.runs) {
    if (!run.ok) continue;
    if (!col.count(run.entry)) {
      col[run.entry] = c.categories.size();
      c.categories.push_back(entries_[run.entry].name);
      c.series[0].values.emplace_back();
    }
    c.series[0].values[col[run.entry]].push_back(run.scores.overall);
  }
  return c;
}

}  // namespace ebba::app
