// `ebba experiment fixed-vs-adaptive`: every kind in the summary with the schema of the README,
// best_fixed and the adaptive summaries consistent with the runs, the same runs whatever --jobs,
// a valid PNG, bad input rejected with exit 2, an empty library, and an interrupt that leaves
// no summary. A short test track (the 0.1 m step of drc) and a few simulated seconds per run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "cli_run.h"
#include "core/resources.h"
#include "experiment_test_util.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string& kTrack = experiment_test::stepTrack();

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("ebba_experiment_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using experiment_test::recordLibrary;

json readJson(const fs::path& p) {
  std::ifstream f(p);
  return json::parse(f);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string experiment(const std::string& lib, const fs::path& out, int seeds, int jobs,
                       double max_time) {
  std::ostringstream s;
  s << "experiment fixed-vs-adaptive --robot hexapod --track " << kTrack << " --library " << lib
    << " --seeds " << seeds << " --jobs " << jobs << " --max-time " << max_time << " --out "
    << out.string();
  return s.str();
}

size_t hexapodPresets() {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(ebba::resourceRoot()) / "behaviors")) {
    const std::string f = e.path().filename().string();
    if (e.path().extension() == ".yaml" && f.rfind("hexapod_", 0) == 0) ++n;
  }
  return n;
}

// The first child process of `pid` (a worker of the experiment), waiting up to 30 s; 0: none.
pid_t firstWorker(pid_t pid) {
  const std::string children =
      "/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children";
  for (int i = 0; i < 3000; ++i) {
    pid_t worker = 0;
    std::ifstream(children) >> worker;
    if (worker > 0) return worker;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}

}  // namespace

TEST(Experiment, SummaryHasEveryKindIsConsistentAndDoesNotDependOnJobs) {
  const fs::path dir = scratch("full");
  const std::string lib = recordLibrary(dir);
  const int seeds = 2;
  const CliResult one = runCli(experiment(lib, dir / "jobs1", seeds, 1, 3.0));
  ASSERT_EQ(one.status, 0) << one.out;
  // Progress: one line per finished run, with the time left.
  EXPECT_NE(one.out.find("left"), std::string::npos) << one.out;
  const CliResult two = runCli(experiment(lib, dir / "jobs2", seeds, 2, 3.0));
  ASSERT_EQ(two.status, 0) << two.out;

  const json a = readJson(dir / "jobs1" / "summary.json");
  const json b = readJson(dir / "jobs2" / "summary.json");
  EXPECT_EQ(a.at("robot"), "hexapod");
  EXPECT_EQ(a.at("track"), "drc_step");

  // Deterministic per seed: the same runs, bit for bit, with 1 or 2 workers.
  EXPECT_EQ(a.at("runs").dump(), b.at("runs").dump());
  EXPECT_EQ(a.at("best_fixed"), b.at("best_fixed"));

  // Every run at the robot's own physics (the hexapod's warm start), named in the summary;
  // --physics rigid runs them at the defaults, which walk other trajectories.
  EXPECT_EQ(a.at("physics").at("warm_start"), true) << a.at("physics").dump();
  EXPECT_EQ(a.at("physics").at("iterations"), 10) << a.at("physics").dump();
  const CliResult rigid = runCli(experiment(lib, dir / "rigid", 1, 2, 3.0) + " --physics rigid");
  ASSERT_EQ(rigid.status, 0) << rigid.out;
  const json c = readJson(dir / "rigid" / "summary.json");
  EXPECT_EQ(c.at("physics").at("warm_start"), false) << c.at("physics").dump();
  EXPECT_EQ(c.at("physics").at("iterations"), 40) << c.at("physics").dump();
  ASSERT_FALSE(c.at("runs").empty());
  EXPECT_NE(c.at("runs").at(0).at("scores").dump(), a.at("runs").at(0).at("scores").dump());

  std::map<std::string, std::map<std::string, std::set<int>>> seedsOf;  // kind -> name -> seeds
  std::map<std::string, std::vector<double>> overallOf;                 // name -> overall
  std::map<std::string, std::map<std::string, std::vector<double>>> partsOf;  // name -> score
  std::map<std::string, int> completedOf, failuresOf;
  std::map<std::string, std::string> kindOf;
  for (const json& r : a.at("runs")) {
    for (const char* k : {"name", "kind", "seed", "completed", "failures", "traversal_time_s"}) {
      ASSERT_TRUE(r.contains(k)) << k << " in " << r.dump();
    }
    const json& s = r.at("scores");
    for (const char* k :
         {"accuracy", "efficiency", "stability", "failures", "completed", "overall"}) {
      ASSERT_TRUE(s.contains(k)) << k << " in " << r.dump();
    }
    EXPECT_GE(s.at("overall").get<double>(), 0.0);
    EXPECT_LE(s.at("overall").get<double>(), 100.0);
    EXPECT_EQ(s.at("completed"), r.at("completed"));
    EXPECT_EQ(s.at("failures"), r.at("failures"));
    EXPECT_GT(r.at("traversal_time_s").get<double>(), 0.0);
    EXPECT_LE(r.at("traversal_time_s").get<double>(), 3.0 + 0.05);
    const std::string name = r.at("name"), kind = r.at("kind");
    EXPECT_TRUE(seedsOf[kind][name].insert(r.at("seed").get<int>()).second) << "twice: " << name;
    overallOf[name].push_back(s.at("overall").get<double>());
    for (const char* k : {"accuracy", "efficiency", "stability"})
      partsOf[name][k].push_back(s.at(k).get<double>());
    completedOf[name] += r.at("completed").get<bool>() ? 1 : 0;
    failuresOf[name] += r.at("failures").get<int>();
    kindOf[name] = kind;
  }
  // Counts: one default, every shipped preset, 3 library cases, cbr and model; each at every
  // seed 1..N.
  ASSERT_EQ(seedsOf.size(), 5u) << a.at("runs").dump();
  EXPECT_EQ(seedsOf["default"].size(), 1u);
  EXPECT_EQ(seedsOf["preset"].size(), hexapodPresets());
  EXPECT_EQ(seedsOf["library"].size(), 3u);
  EXPECT_EQ(seedsOf["cbr"].size(), 1u);
  EXPECT_EQ(seedsOf["model"].size(), 1u);
  for (const auto& [kind, names] : seedsOf) {
    for (const auto& [name, s] : names) EXPECT_EQ(s, (std::set<int>{1, 2})) << kind << " " << name;
  }
  EXPECT_TRUE(a.at("failed_runs").empty());

  // The library's 3 are the best of the screened cases at seed 1 (the screening holds the
  // seed-1 results of up to 10 cases).
  const json& screening = a.at("library_screening");
  ASSERT_GE(screening.size(), 3u);
  ASSERT_LE(screening.size(), 10u);
  std::vector<double> kept, dropped;
  for (const json& c : screening) {
    (c.at("selected").get<bool>() ? kept : dropped).push_back(c.at("overall").get<double>());
    if (c.at("selected").get<bool>()) {
      EXPECT_EQ(kindOf[c.at("name").get<std::string>()], "library");
    }
  }
  ASSERT_EQ(kept.size(), 3u);
  for (double d : dropped) EXPECT_LE(d, *std::min_element(kept.begin(), kept.end()));

  // best_fixed: the fixed behavior with the highest median overall.
  std::string best;
  for (const auto& [name, v] : overallOf) {
    if (kindOf[name] == "cbr" || kindOf[name] == "model") continue;
    if (best.empty() || median(v) > median(overallOf[best])) best = name;
  }
  const json& bf = a.at("best_fixed");
  EXPECT_DOUBLE_EQ(bf.at("overall_median").get<double>(), median(overallOf[best]));
  EXPECT_DOUBLE_EQ(median(overallOf[bf.at("name").get<std::string>()]), median(overallOf[best]));
  EXPECT_EQ(bf.at("completed_all").get<bool>(),
            completedOf[bf.at("name").get<std::string>()] == seeds);
  // Each summary names the medians of the scores its overall one is made of.
  const auto partsMatch = [&](const json& summary, const std::string& name) {
    for (const char* k : {"accuracy", "efficiency", "stability"}) {
      EXPECT_DOUBLE_EQ(summary.at("scores_median").at(k).get<double>(), median(partsOf[name][k]))
          << name << " " << k;
    }
  };
  partsMatch(bf, bf.at("name").get<std::string>());
  for (const char* mode : {"cbr", "model"}) {
    const json& m = a.at(mode);
    partsMatch(m, mode);
    EXPECT_DOUBLE_EQ(m.at("overall_median").get<double>(), median(overallOf[mode])) << mode;
    EXPECT_EQ(m.at("completed_all").get<bool>(), completedOf[mode] == seeds) << mode;
    EXPECT_EQ(m.at("failures_total").get<int>(), failuresOf[mode]) << mode;
  }

  // summary.md: a row per behavior or mode.
  std::ifstream md(dir / "jobs1" / "summary.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("| [min, max] | accuracy | efficiency | stability |"), std::string::npos)
      << table;
  for (const auto& [name, v] : overallOf) {
    char row[160];
    std::snprintf(row, sizeof row, "| %s | %s | %.1f | [", kindOf[name].c_str(), name.c_str(),
                  median(v));
    const size_t at = table.find(row);
    ASSERT_NE(at, std::string::npos) << row << "\n" << table;
    // The parts' medians follow the overall's spread.
    std::snprintf(row, sizeof row, "] | %.1f | %.1f | %.1f | ", median(partsOf[name]["accuracy"]),
                  median(partsOf[name]["efficiency"]), median(partsOf[name]["stability"]));
    EXPECT_NE(table.find(row, at), std::string::npos) << name << ": " << row << "\n" << table;
  }
  EXPECT_NE(table.find("points against it; median accuracy "), std::string::npos) << table;

  // summary.png: a PNG (signature, IHDR) of a real size, not an empty canvas.
  const fs::path png = dir / "jobs1" / "summary.png";
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 5000u);
  std::ifstream f(png, std::ios::binary);
  std::string head(24, '\0');
  f.read(head.data(), 24);
  EXPECT_EQ(head.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(head.substr(12, 4), "IHDR");
  const auto be32 = [&](size_t at) {
    return (static_cast<unsigned char>(head[at]) << 24) |
           (static_cast<unsigned char>(head[at + 1]) << 16) |
           (static_cast<unsigned char>(head[at + 2]) << 8) |
           static_cast<unsigned char>(head[at + 3]);
  };
  EXPECT_GE(be32(16), 640u);
  EXPECT_GE(be32(20), 400u);
  // No temporary file stays behind.
  for (const auto& e : fs::directory_iterator(dir / "jobs1")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  fs::remove_all(dir);
}

TEST(Experiment, EmptyLibraryHasNoLibraryKindAndStillRunsTheModes) {
  const fs::path dir = scratch("empty");
  const std::string lib = (dir / "empty.ebba").string();
  ASSERT_EQ(runCli("kb create --robot hexapod --library " + lib).status, 0);
  const CliResult r = runCli(experiment(lib, dir / "out", 1, 2, 2.0));
  ASSERT_EQ(r.status, 0) << r.out;
  const json s = readJson(dir / "out" / "summary.json");
  std::set<std::string> kinds;
  for (const json& run : s.at("runs")) kinds.insert(run.at("kind").get<std::string>());
  EXPECT_EQ(kinds, (std::set<std::string>{"default", "preset", "cbr", "model"}));
  EXPECT_TRUE(s.at("library_screening").empty());
  EXPECT_TRUE(s.at("cbr").contains("overall_median"));
  EXPECT_TRUE(s.at("model").contains("overall_median"));
  std::ifstream md(dir / "out" / "summary.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("holds no case"), std::string::npos) << text;
  // The thesis' controller unless the options say otherwise; the summary names it.
  EXPECT_EQ(s.at("controller").at("edr_inhibition"), "axes");
  EXPECT_EQ(s.at("controller").at("lift_guard_s").get<double>(), 0.0);
  const CliResult o = runCli(experiment(lib, dir / "out2", 1, 2, 2.0) +
                             " --edr-inhibition corner --lift-guard 1.5");
  ASSERT_EQ(o.status, 0) << o.out;
  const json s2 = readJson(dir / "out2" / "summary.json");
  EXPECT_EQ(s2.at("controller").at("edr_inhibition"), "corner");
  EXPECT_EQ(s2.at("controller").at("lift_guard_s").get<double>(), 1.5);
  fs::remove_all(dir);
}

// --prio, --k and --merge reach the configurators and --follow-hold every run: the case-based
// run of the experiment is `ebba run`'s with the same options, bit for bit, and the summary
// names them.
TEST(Experiment, TheConfiguratorsOptionsAreEbbaRunsAndNamed) {
  const fs::path dir = scratch("options");
  const std::string lib = recordLibrary(dir);
  // The model-based search unlimited by the clock (--budget-s 0), so that its runs here and in
  // ebba run below are the same whatever the machine's load.
  const std::string opts =
      " --prio scores --k 1 --merge all --follow-hold 1 --velocity-source hybrid --optimizer pso "
      "--budget-s 0";
  const CliResult given = runCli(experiment(lib, dir / "given", 1, 2, 12.0) + opts);
  ASSERT_EQ(given.status, 0) << given.out;
  const CliResult plain = runCli(experiment(lib, dir / "plain", 1, 2, 12.0));
  ASSERT_EQ(plain.status, 0) << plain.out;
  const json a = readJson(dir / "given" / "summary.json");
  const json b = readJson(dir / "plain" / "summary.json");
  EXPECT_EQ(a.at("prioritization").at("name"), "scores");
  EXPECT_EQ(a.at("prioritization").at("w").at("dsa").get<double>(), 1.0);
  EXPECT_EQ(a.at("prioritization").at("w").at("epd").get<double>(), 1.0);
  EXPECT_EQ(a.at("k").get<int>(), 1);
  EXPECT_EQ(a.at("merge"), "all");
  EXPECT_EQ(a.at("follow_hold_cycles").get<double>(), 1.0);
  EXPECT_EQ(a.at("configurator").at("velocity_source"), "hybrid");
  EXPECT_EQ(a.at("configurator").at("optimizer"), "pso");
  EXPECT_EQ(a.at("configurator").at("search_budget_s").get<double>(), 0.0);
  EXPECT_EQ(a.at("configurator").at("k").get<int>(), 1);
  // Not given: ebba run's defaults and the robot's hold.
  EXPECT_EQ(b.at("prioritization").at("name"), "path_following");
  EXPECT_EQ(b.at("k").get<int>(), 3);
  EXPECT_EQ(b.at("merge"), "same-gait");
  EXPECT_EQ(b.at("follow_hold_cycles").get<double>(), 0.5);
  EXPECT_EQ(b.at("configurator").at("velocity_source"), "eq39");
  EXPECT_EQ(b.at("configurator").at("optimizer"), "cmaes");
  EXPECT_EQ(b.at("configurator").at("uncertainty"), true);
  EXPECT_EQ(b.at("configurator").at("search_budget_s").get<double>(), 1.0);
  EXPECT_EQ(b.at("configurator").at("obstacle_clearance_m").get<double>(), 0.05);
  std::ifstream md(dir / "given" / "summary.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("prioritization scores, K 1, merge all, velocity source hybrid, optimizer "
                      "pso, search budget unlimited (evaluations only); the follower holds each "
                      "command 1 step cycles"),
            std::string::npos)
      << text;
  std::ifstream mdPlain(dir / "plain" / "summary.md");
  const std::string plainText((std::istreambuf_iterator<char>(mdPlain)),
                              std::istreambuf_iterator<char>());
  EXPECT_NE(plainText.find("K 3, merge same-gait; the follower"), std::string::npos) << plainText;

  const auto runOf = [](const json& s, const std::string& name) {
    for (const json& r : s.at("runs")) {
      if (r.at("name") == name) return r;
    }
    ADD_FAILURE() << "no run " << name;
    return json();
  };
  const auto run = [&](const std::string& extra, const std::string& report,
                       const std::string& mode = "cbr") {
    const CliResult r =
        runCli("run --robot hexapod --track " + kTrack + " --library " + lib + " --mode " + mode +
               " --seed 1 --max-time 12 --report " + (dir / report).string() + extra);
    EXPECT_EQ(r.status, 0) << r.out;
    return readJson(dir / report);
  };
  // The scores the summary keeps (its schema), to compare with a report's.
  const auto scores = [](const json& r) {
    json s;
    for (const char* k :
         {"accuracy", "efficiency", "stability", "failures", "completed", "overall"}) {
      s[k] = r.at("scores").at(k);
    }
    return s.dump();
  };
  const json withOptions = run(opts, "given.json"), withDefaults = run("", "plain.json");
  // The options change the case-based run (else the comparison below could not fail) ...
  ASSERT_NE(scores(withOptions), scores(withDefaults));
  // ... and the experiment's is ebba run's with the same options.
  EXPECT_EQ(scores(runOf(a, "cbr")), scores(withOptions));
  EXPECT_EQ(scores(runOf(b, "cbr")), scores(withDefaults));
  // The report of ebba run names the same configurator as the summary.
  EXPECT_EQ(withOptions.at("configurator"), a.at("configurator"));
  EXPECT_EQ(withDefaults.at("configurator"), b.at("configurator"));
  // The model-based search's options reach the experiment's model-based runs: its run is ebba
  // run's with the same options (both unlimited by the clock, so the comparison is exact).
  const json modelRun = run(opts, "model.json", "model");
  EXPECT_EQ(scores(runOf(a, "model")), scores(modelRun));
  // The hold is every run's: the default behavior follows the path otherwise.
  EXPECT_NE(scores(runOf(a, "default")), scores(runOf(b, "default")));
  fs::remove_all(dir);
}

TEST(Experiment, BadInputIsExit2NamingTheOptionOrFile) {
  const fs::path dir = scratch("bad");
  const std::string lib = (dir / "h.ebba").string();
  const std::string quad = (dir / "q.ebba").string();
  ASSERT_EQ(runCli("kb create --robot hexapod --library " + lib).status, 0);
  ASSERT_EQ(runCli("kb create --robot quadruped --library " + quad).status, 0);
  const std::string out = (dir / "out").string();
  const std::string base = "experiment fixed-vs-adaptive --max-time 1 --out " + out;
  struct Case {
    std::string args, mentions;
  };
  const std::vector<Case> cases = {
      {base + " --robot nosuchbot --track flat --library " + lib, "nosuchbot"},
      {base + " --robot hexapod --track nosuchtrack --library " + lib, "nosuchtrack"},
      {base + " --robot hexapod --track flat --library " + (dir / "missing.ebba").string(),
       "missing.ebba"},
      {base + " --robot hexapod --track flat --library " + quad, "quadruped"},
      {base + " --robot hexapod --track flat --library " + lib + " --seeds 0", "--seeds"},
      {base + " --robot hexapod --track flat --library " + lib + " --seeds 101", "--seeds"},
      {base + " --robot hexapod --track flat --library " + lib + " --jobs 0", "--jobs"},
      {base + " --robot hexapod --track flat --library " + lib + " --edr-inhibition x",
       "--edr-inhibition"},
      {base + " --robot hexapod --track flat --library " + lib + " --lift-guard -1",
       "--lift-guard"},
      {base + " --robot hexapod --track flat --library " + lib + " --prio fastest", "fastest"},
      {base + " --robot hexapod --track flat --library " + lib + " --k 0", "--k"},
      {base + " --robot hexapod --track flat --library " + lib + " --merge tripod",
       "--merge: unknown merge rule 'tripod'"},
      {base + " --robot hexapod --track flat --library " + lib + " --follow-hold 11",
       "--follow-hold"},
      {base + " --robot hexapod --track flat --library " + lib + " --optimizer simplex",
       "--optimizer: unknown optimizer 'simplex'"},
      {base + " --robot hexapod --track flat --library " + lib + " --budget-s -1", "--budget-s"},
      {base + " --robot hexapod --track flat --library " + lib + " --velocity-source x",
       "--velocity-source"},
      {base + " --robot hexapod --track flat --library " + lib + " --model-step-lengths x",
       "--model-step-lengths: unknown rule 'x' (one of searched, command)"},
      {base + " --robot hexapod --track flat --library " + lib +
           " --model-step-lengths command --velocity-source experience",
       "--model-step-lengths command needs --velocity-source eq39, not experience"},
      {base + " --robot hexapod --track flat --library " + lib + " --k 2.5",
       "option --k: '2.5' is not an integer"},
      {base + " --robot hexapod --track flat --library " + lib +
           " --obstacle-clearance 0.1 --no-obstacle-clearance",
       "exclude each other"},
      {"experiment fixed-vs-adaptive --robot hexapod --track flat --library " + lib, "--out"},
      {"experiment nosuch --robot hexapod", "nosuch"},
  };
  for (const Case& c : cases) {
    const CliResult r = runCli(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.mentions), std::string::npos) << c.args << "\n" << r.out;
  }
  // An --out that cannot be a folder (below a regular file; as root, permissions do not stop).
  const std::string file = (dir / "a_file").string();
  std::ofstream(file) << "x";
  const CliResult r =
      runCli("experiment fixed-vs-adaptive --robot hexapod --track flat --library " + lib +
             " --max-time 1 --out " + file + "/sub");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  fs::remove_all(dir);
}

// Starts `ebba experiment fixed-vs-adaptive` on the test track as a child process (output
// discarded), for the tests that signal it or its workers; returns its pid (-1: fork failed).
pid_t startExperiment(const std::string& lib, const std::string& out, int seeds, int max_time) {
  const std::string s = std::to_string(seeds), t = std::to_string(max_time);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  std::freopen("/dev/null", "w", stdout);
  std::freopen("/dev/null", "w", stderr);
  ::execl(EBBA_CLI, EBBA_CLI, "experiment", "fixed-vs-adaptive", "--robot", "hexapod", "--track",
          kTrack.c_str(), "--library", lib.c_str(), "--seeds", s.c_str(), "--max-time", t.c_str(),
          "--out", out.c_str(), static_cast<char*>(nullptr));
  ::_exit(127);
}

TEST(Experiment, InterruptLeavesNoSummary) {
  const fs::path dir = scratch("interrupt");
  const std::string lib = (dir / "h.ebba").string();
  ASSERT_EQ(runCli("kb create --robot hexapod --library " + lib).status, 0);
  const fs::path out = dir / "out";
  const pid_t pid = startExperiment(lib, out.string(), 3, 60);
  ASSERT_GT(pid, 0);
  // Once a worker runs, the runs are under way (the whole experiment takes minutes).
  ASSERT_GT(firstWorker(pid), 0) << "no worker process appeared";
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "summary.md"));
  EXPECT_FALSE(fs::exists(out / "summary.png"));
  fs::remove_all(dir);
}

TEST(Experiment, AKilledWorkerIsAFailedRunAndExit4) {
  const fs::path dir = scratch("killed");
  const std::string lib = (dir / "h.ebba").string();
  ASSERT_EQ(runCli("kb create --robot hexapod --library " + lib).status, 0);
  const fs::path out = dir / "out";
  const pid_t pid = startExperiment(lib, out.string(), 1, 8);
  ASSERT_GT(pid, 0);
  // The first worker that shows up is killed (one run per worker process).
  const pid_t worker = firstWorker(pid);
  ASSERT_GT(worker, 0) << "no worker process appeared";
  ::kill(worker, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 4);
  // The summary of the other runs is written; the killed one is listed as failed, not lost.
  const json s = readJson(out / "summary.json");
  ASSERT_EQ(s.at("failed_runs").size(), 1u) << s.dump(1);
  EXPECT_NE(s.at("failed_runs")[0].at("error").get<std::string>().find("signal 9"),
            std::string::npos);
  EXPECT_EQ(s.at("runs").size(), 1 + hexapodPresets() + 2 - 1);
  fs::remove_all(dir);
}
