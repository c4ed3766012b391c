// `ebba kb`: behavior library files (thesis 4.2, 4.4.2): create one, print Table 4.1 statistics,
// list experiences, merge operator libraries, and export/import CSV.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "adaptation/experience_csv.h"
#include "adaptation/knowledge_base.h"
#include "adaptation/run_trace.h"
#include "app/cli/cli.h"
#include "core/input_error.h"
#include "core/number_text.h"
#include "core/resources.h"
#include "core/robot_description.h"

namespace ebba::app {
namespace {

using namespace ebba::adaptation;
using nlohmann::json;

const char* kUsage =
    "ebba kb SUBCOMMAND [OPTIONS]   behavior library files (resources/libraries/README.md)\n"
    "  create --robot R --library FILE [--config FILE.yaml]\n"
    "      a new, empty library; the configuration defaults to resources/libraries/R.yaml\n"
    "  stats  --library FILE [filters] [--json] [--runs [--compare A,B [--every M=5]\n"
    "         [--score overall|accuracy|efficiency|stability]]]\n"
    "      Table 4.1 per knowledge base (B, Z, A, experiences, behaviors, average\n"
    "      evaluations per behavior, experience time in h) and a total per setup;\n"
    "      --runs: the library's run history (scored runs of the station, run, record);\n"
    "      --compare: runs A and B (ids from --runs) where they were, every M metres of\n"
    "      the path both covered: time, score, failures, and B's lead in points\n"
    "  list   --library FILE [--limit N (20, 0: all)] [filters]\n"
    "  merge  --into FILE FROM.ebba...\n"
    "      adds every experience of the FROM libraries (same robot); creates FILE with the\n"
    "      first one's configuration if it does not exist\n"
    "  export --library FILE --out FILE.csv [filters]\n"
    "  import --library FILE --csv FILE.csv     all rows or none\n"
    "  set    --library FILE --context-exponent G|none\n"
    "      the case-based configurator's G of this knowledge (s_c = s_a s_z^G, G in\n"
    "      [1, 1000]; none: eq. 5.2); kb standard sets its recipe's, kb stats shows it\n"
    "  generate --robot R --grid FILE.yaml --scenarios FILE.yaml --library FILE [--jobs N]\n"
    "      automated behavior evaluation (ebba help 'kb generate'; resources/generation/)\n"
    "  standard --robot R --library FILE [--scale quick|full] [--jobs N]\n"
    "      the robot's standard knowledge base: its scripted operators' recordings and a grid\n"
    "      over obstacle scenes (ebba help 'kb standard'; resources/standard/)\n"
    "filters: --setup S | --all-setups (setups never mix: without either, the one setup in\n"
    "  the library), --action A, --controller C, --operator O, --session S, --track T,\n"
    "  --label L, --selection manual|auto\n"
    "examples:\n"
    "  ebba kb create --robot hexapod --library op1.ebba\n"
    "  ebba kb merge --into in.ebba op1.ebba op2.ebba op3.ebba\n"
    "  ebba kb stats --library in.ebba --setup sim\n"
    "  ebba kb export --library in.ebba --setup sim --out in.csv";

// Reads the filter options; resolves the setup as documented in the usage.
ExperienceFilter readFilter(Args& args, const BehaviorLibrary* lib, bool resolve_setup = true) {
  ExperienceFilter f;
  f.setup = args.str("setup", "");
  f.all_setups = args.flag("all-setups");
  if (!f.setup.empty() && f.all_setups) {
    throw InputError("kb: give --setup or --all-setups, not both");
  }
  f.action = args.str("action", "");
  f.motion_controller = args.str("controller", "");
  f.operator_name = args.str("operator", "");
  f.session = args.str("session", "");
  f.track = args.str("track", "");
  f.label = args.str("label", "");
  if (args.has("selection")) {
    Selection s;
    const std::string v = args.str("selection", "");
    if (!parseSelection(v, &s)) {
      throw InputError("kb: --selection must be manual or auto, not '" + v + "'");
    }
    f.selection = s;
  }
  if (lib && !f.setup.empty() && !lib->config().findSetup(f.setup)) {
    std::string names;
    for (const auto& s : lib->config().setups) names += (names.empty() ? "" : ", ") + s.name;
    throw InputError(
        lib->path(), 0,
        "--setup: unknown setup '" + f.setup + "' (the library declares " + names + ")");
  }
  if (lib && resolve_setup && f.setup.empty() && !f.all_setups) {
    const auto used = lib->setupsInUse();
    if (used.size() > 1) {
      std::string names;
      for (const auto& s : used) names += (names.empty() ? "" : ", ") + s;
      throw InputError(lib->path(), 0,
                       "the library holds experiences of the setups " + names +
                           ", which never mix: choose one with --setup or pass --all-setups");
    }
    f.setup = used.empty() ? lib->config().setups.front().name : used.front();
  }
  return f;
}

json statsJson(const KnowledgeBaseStats& s) {
  return {{"id", s.id},
          {"setup", s.key.setup},
          {"action", s.key.action},
          {"motion_controller", s.key.motion_controller},
          {"selection", selectionName(s.key.selection)},
          {"label", s.key.label},
          {"B", s.B},
          {"Z", s.Z},
          {"A", s.A},
          {"experiences", s.experiences},
          {"behaviors", s.behaviors},
          {"avg_evaluations", s.avg_evaluations},
          {"hours", s.hours}};
}

void printStatsRow(const KnowledgeBaseStats& s, const std::string& id) {
  std::printf("%-16s %-6s %-8s %-6s %3d %3d %3d %12lld %10lld %10.1f %10.2f\n", id.c_str(),
              s.key.setup.c_str(), s.key.action.c_str(), s.key.motion_controller.c_str(), s.B, s.Z,
              s.A, static_cast<long long>(s.experiences), static_cast<long long>(s.behaviors),
              s.avg_evaluations, s.hours);
}

int kbCreate(Args& args) {
  const std::string robot = args.required("robot");
  const std::string path = args.required("library");
  std::string config_file = args.str("config", "");
  args.finish();
  // --robot is a name or a robot folder: the library names the robot by its robot.yaml name.
  const std::string name = loadRobotDescription(resolveRobotDir(robot)).name;
  if (config_file.empty()) config_file = LibraryConfig::fileFor(name);
  const LibraryConfig config = LibraryConfig::loadFile(config_file);
  if (config.robot != name) {
    throw InputError(config_file, 0,
                     "the configuration is for robot '" + config.robot + "', not '" + name + "'");
  }
  std::ifstream in(config_file);
  std::stringstream text;
  text << in.rdbuf();
  BehaviorLibrary::create(path, config, text.str());
  std::cout << "created " << path << " (robot " << name << ", config " << config_file << ")\n";
  return 0;
}

// The run history (table runs): one scored run per row, oldest first.
int kbRuns(const BehaviorLibrary& lib, bool as_json) {
  const auto runs = lib.runs();
  if (as_json) {
    json out = json::array();
    for (const auto& r : runs) {
      out.push_back({{"id", r.id},
                     {"started", r.started},
                     {"robot", r.robot},
                     {"track", r.track},
                     {"operator", r.operator_name},
                     {"mode", r.mode},
                     {"duration_s", r.duration_s},
                     {"scores",
                      {{"accuracy", r.accuracy},
                       {"efficiency", r.efficiency},
                       {"stability", r.stability},
                       {"failures", r.failures},
                       {"completed", r.completed},
                       {"progress", r.progress},
                       {"overall", r.overall}}},
                     {"settings", json::parse(r.settings, nullptr, false)}});
    }
    std::cout << json{{"library", lib.path()}, {"runs", out}}.dump(2) << "\n";
    return 0;
  }
  std::printf("%4s %-24s %-10s %-10s %-6s %8s %6s %6s %6s %4s %4s %7s\n", "id", "started", "track",
              "operator", "mode", "time [s]", "acc %", "eff %", "stab %", "fail", "done",
              "overall");
  for (const auto& r : runs) {
    std::printf("%4lld %-24s %-10s %-10s %-6s %8.1f %6.1f %6.1f %6.1f %4d %4s %7.1f\n",
                static_cast<long long>(r.id), r.started.c_str(), r.track.c_str(),
                r.operator_name.c_str(), r.mode.c_str(), r.duration_s, r.accuracy, r.efficiency,
                r.stability, r.failures, r.completed ? "yes" : "no", r.overall);
  }
  if (runs.empty()) std::cout << "(no runs)\n";
  return 0;
}

// Two runs' score traces at the same path distance (table run_trace).
int kbCompareRuns(const BehaviorLibrary& lib, const std::vector<std::int64_t>& ids, double every_m,
                  TraceScore score, bool as_json) {
  const auto runs = lib.runs();
  const auto find = [&](std::int64_t id) -> const RunEntry& {
    for (const RunEntry& r : runs)
      if (r.id == id) return r;
    throw InputError(
        lib.path(), 0,
        "no run " + std::to_string(id) + " in the library (kb stats --runs lists them)");
  };
  const RunEntry& a = find(ids[0]);
  const RunEntry& b = find(ids[1]);
  const auto ta = lib.runTrace(a.id), tb = lib.runTrace(b.id);
  for (const RunEntry* r : {&a, &b}) {
    if ((r == &a ? ta : tb).empty())
      throw InputError(
          lib.path(), 0,
          "run " + std::to_string(r->id) + " has no score trace (stored before schema version 3)");
  }
  const TraceComparison c = compareTraces(ta, tb, every_m, score);
  const char* name = traceScoreName(score);
  if (as_json) {
    json rows = json::array();
    for (const TraceComparisonRow& r : c.rows) {
      rows.push_back(
          {{"s_m", r.s_m},
           {"a", {{"t_s", r.a.t_s}, {name, scoreOf(r.a, score)}, {"failures", r.a.failures}}},
           {"b", {{"t_s", r.b.t_s}, {name, scoreOf(r.b, score)}, {"failures", r.b.failures}}},
           {"lead", scoreOf(r.b, score) - scoreOf(r.a, score)}});
    }
    std::cout << json{{"library", lib.path()},
                      {"a", a.id},
                      {"b", b.id},
                      {"score", name},
                      {"common_m", c.common_m},
                      {"mean_lead", c.mean_difference},
                      {"end_lead", c.end_difference},
                      {"lead_changes_m", c.lead_changes_m},
                      {"rows", rows}}
                     .dump(2)
              << "\n";
    return 0;
  }
  for (const RunEntry* r : {&a, &b}) {
    std::printf("%s: run %lld, %s, %s, %s on %s, %.1f s, %s, overall %.1f %%\n",
                r == &a ? "A" : "B", static_cast<long long>(r->id), r->started.c_str(),
                r->operator_name.c_str(), r->mode.c_str(), r->track.c_str(), r->duration_s,
                r->completed ? "completed" : "not completed", r->overall);
  }
  std::printf("%8s %8s %8s %9s %9s %7s %6s %6s\n", "s [m]", "A t [s]", "B t [s]", "A %", "B %",
              "B lead", "A fail", "B fail");
  for (const TraceComparisonRow& r : c.rows) {
    std::printf("%8.1f %8.1f %8.1f %9.1f %9.1f %+7.1f %6d %6d\n", r.s_m, r.a.t_s, r.b.t_s,
                scoreOf(r.a, score), scoreOf(r.b, score), scoreOf(r.b, score) - scoreOf(r.a, score),
                r.a.failures, r.b.failures);
  }
  if (c.rows.empty()) {
    std::printf("(the two runs share no stretch of path)\n");
    return 0;
  }
  std::printf(
      "%s over the %.1f m both covered: B leads by %+.1f points on average, %+.1f at %.1f m", name,
      c.common_m, c.mean_difference, c.end_difference, c.rows.back().s_m);
  if (!c.lead_changes_m.empty()) {
    std::printf("; the lead changed at");
    for (double m : c.lead_changes_m) std::printf(" %.1f", m);
    std::printf(" m");
  }
  std::printf("\n");
  return 0;
}

int kbStats(Args& args) {
  const std::string path = args.required("library");
  const bool as_json = args.flag("json");
  const BehaviorLibrary lib = BehaviorLibrary::open(path);
  if (args.flag("runs")) {
    if (args.has("compare")) {
      std::vector<std::int64_t> ids;
      for (double v : args.nums("compare", 2)) {
        if (!(v >= 1.0 && v <= 9e15 && v == std::floor(v)))
          throw InputError("kb stats: --compare takes two run ids (kb stats --runs lists them)");
        ids.push_back(static_cast<std::int64_t>(v));
      }
      const double every = args.num("every", 5.0, 0.1, 1000.0);
      std::vector<std::string> names;
      for (const TraceScoreInfo& t : kTraceScores) names.push_back(t.name);
      const std::string sc = args.list("score", "overall", names)[0];
      args.finish();
      TraceScore score = TraceScore::Overall;
      for (const TraceScoreInfo& t : kTraceScores)
        if (sc == t.name) score = t.score;
      return kbCompareRuns(lib, ids, every, score, as_json);
    }
    args.finish();
    return kbRuns(lib, as_json);
  }
  ExperienceFilter f = readFilter(args, &lib, false);
  args.finish();
  // One block per setup: experiences of different setups are never summed (thesis 4.2).
  std::vector<std::string> setups;
  if (!f.setup.empty()) {
    setups = {f.setup};
  } else {
    setups = lib.setupsInUse();
  }
  const std::optional<double> g = lib.contextExponent();
  json out = {{"library", path},
              {"robot", lib.robot()},
              {"context_exponent", g ? json(*g) : json(nullptr)},
              {"knowledge_bases", json::array()},
              {"totals", json::array()}};
  if (!as_json) {
    std::printf("%-16s %-6s %-8s %-6s %3s %3s %3s %12s %10s %10s %10s\n", "Identifier", "setup",
                "action", "ctrl", "B", "Z", "A", "Experiences", "Behaviors", "Avg.Eval.",
                "Time [h]");
  }
  for (const auto& setup : setups) {
    ExperienceFilter g = f;
    g.setup = setup;
    g.all_setups = false;
    const auto rows = lib.statsPerKnowledgeBase(g);
    KnowledgeBaseStats total = lib.stats(g);
    total.key.setup = setup;
    for (const auto& r : rows) {
      if (as_json) {
        out["knowledge_bases"].push_back(statsJson(r));
      } else {
        printStatsRow(r, r.id);
      }
    }
    if (as_json) {
      out["totals"].push_back(statsJson(total));
    } else {
      printStatsRow(total, "total");
    }
  }
  if (as_json) {
    std::cout << out.dump(2) << "\n";
  } else {
    if (setups.empty()) std::cout << "(no experiences)\n";
    if (g) std::printf("case-based context exponent G (s_c = s_a s_z^G): %g\n", *g);
  }
  return 0;
}

int kbList(Args& args) {
  const std::string path = args.required("library");
  const long long limit = args.integer("limit", 20, 0, 1000000000LL);
  if (limit < 0) throw InputError("kb list: --limit must be >= 0");
  const BehaviorLibrary lib = BehaviorLibrary::open(path);
  ExperienceFilter f = readFilter(args, &lib);
  args.finish();
  f.limit = limit;
  std::printf("%6s %-12s %-10s %-8s %-8s %-24s %8s %8s %6s", "id", "kb", "operator", "session",
              "track", "wall_time", "sim [s]", "cycle[s]", "b_id");
  for (const auto& z : contextInfo()) std::printf(" %15s", z.name);
  for (const auto& p : performanceInfo()) std::printf(" %12s", p.name);
  std::printf("\n");
  for (const auto& e : lib.experiences(f)) {
    const KnowledgeBaseKey key{e.setup, e.action, e.motion_controller, e.selection, e.label};
    std::printf("%6lld %-12s %-10s %-8s %-8s %-24s %8.2f %8.3f %6lld", static_cast<long long>(e.id),
                knowledgeBaseId(lib.config(), key).c_str(), e.operator_name.c_str(),
                e.session.c_str(), e.track.c_str(), e.wall_time.c_str(), e.sim_time,
                e.cycle_duration, static_cast<long long>(e.behavior_id));
    for (double v : e.z) std::printf(" %15.4g", v);
    for (double v : e.p) std::printf(" %12.4g", v);
    std::printf("\n");
  }
  const std::int64_t n = lib.experienceCount(f);
  if (limit > 0 && n > limit)
    std::printf("(%lld of %lld shown)\n", limit, static_cast<long long>(n));
  return 0;
}

int kbMerge(Args& args) {
  const std::string into = args.required("into");
  args.allowPositional();
  args.finish();
  const auto from = args.positional();
  if (from.empty()) throw InputError("kb merge: name at least one library to merge FROM");
  // All or nothing over every source: a library created here is removed again when the merge
  // fails, and an existing one is left as it was (one transaction, BehaviorLibrary::mergeFrom).
  bool created = false;
  if (!std::filesystem::exists(into)) {
    const BehaviorLibrary first = BehaviorLibrary::open(from.front());
    BehaviorLibrary::create(into, first.config(), first.metaValue("config_source"));
    created = true;
  }
  BehaviorLibrary::MergeCounts counts;
  std::int64_t n_total = 0;
  try {
    BehaviorLibrary lib = BehaviorLibrary::open(into);
    counts = lib.mergeFrom(from);
    ExperienceFilter all;
    all.all_setups = true;
    n_total = lib.experienceCount(all);
  } catch (...) {
    if (created) {
      std::error_code ec;
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(into + suffix, ec);
    }
    throw;
  }
  if (created)
    std::cout << "created " << into << " with the configuration of " << from.front() << "\n";
  for (size_t i = 0; i < from.size(); ++i) {
    std::cout << "merged " << counts.added[i] << " experiences from " << from[i];
    if (counts.skipped[i] > 0) std::cout << " (" << counts.skipped[i] << " already present)";
    std::cout << "\n";
  }
  std::cout << into << ": " << n_total << " experiences (" << counts.total_added << " added)\n";
  return 0;
}

int kbExport(Args& args) {
  const std::string path = args.required("library");
  const std::string out = args.required("out");
  const BehaviorLibrary lib = BehaviorLibrary::open(path);
  const ExperienceFilter f = readFilter(args, &lib);
  args.finish();
  const std::int64_t n = exportExperienceCsv(lib, f, out);
  std::cout << "exported " << n << " experiences to " << out << "\n";
  return 0;
}

int kbImport(Args& args) {
  const std::string path = args.required("library");
  const std::string csv = args.required("csv");
  args.finish();
  BehaviorLibrary lib = BehaviorLibrary::open(path);
  const std::int64_t n = importExperienceCsv(lib, csv);
  std::cout << "imported " << n << " experiences from " << csv << " into " << path << "\n";
  return 0;
}

int kbSet(Args& args) {
  const std::string path = args.required("library");
  const std::string g = args.required("context-exponent");
  args.finish();
  BehaviorLibrary lib = BehaviorLibrary::open(path);
  if (g == "none") {
    lib.clearContextExponent();
    std::cout << path << ": no context exponent of its own (eq. 5.2, G = 1)\n";
    return 0;
  }
  const std::optional<double> v = parseDouble(g);
  if (!v) throw InputError("kb set: --context-exponent must be a number in [1, 1000] or none");
  lib.setContextExponent(*v);
  std::cout << path << ": context exponent " << formatDouble(*v) << "\n";
  return 0;
}

int cmdKb(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0].rfind("--", 0) == 0) {
    throw InputError("kb: missing subcommand (create, stats, list, merge, export, import, set)");
  }
  const std::string sub = argv[0];
  if (sub == "generate") return commandRegistry()["kb generate"].run({++argv.begin(), argv.end()});
  if (sub == "standard") return commandRegistry()["kb standard"].run({++argv.begin(), argv.end()});
  Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), "kb " + sub);
  if (sub != "merge" && !args.positional().empty()) {
    throw InputError("kb " + sub + ": unexpected argument '" + args.positional().front() + "'");
  }
  if (sub == "create") return kbCreate(args);
  if (sub == "stats") return kbStats(args);
  if (sub == "list") return kbList(args);
  if (sub == "merge") return kbMerge(args);
  if (sub == "export") return kbExport(args);
  if (sub == "import") return kbImport(args);
  if (sub == "set") return kbSet(args);
  throw InputError("kb: unknown subcommand '" + sub +
                   "' (create, stats, list, merge, export, import, set, generate, standard)");
}

}  // namespace

EBBA_COMMAND("kb",
             "behavior library files: create, stats, list, merge, export, import, set, generate, "
             "standard",
             kUsage, cmdKb);

}  // namespace ebba::app
