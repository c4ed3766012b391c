// The experiment harness (`ebba experiment list`, `run NAME`): jobs in worker processes with
// every result stored at once and found again (resume), failures and killed workers as failed
// jobs, a stored file that does not parse named; and each experiment end to end at a toy size
// through the CLI: the four output files and their formats, and an interrupted run that resumes
// to exactly the uninterrupted result.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/station/experiment_harness.h"
#include "app/station/experiments.h"
#include "cli_run.h"
#include "core/input_error.h"
#include "experiment_test_util.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace ebba::app {
namespace {

const std::string& kTrack = experiment_test::stepTrack();
using experiment_test::scratch;

HarnessOptions options(const fs::path& dir, int jobs = 2) {
  HarnessOptions o;
  o.name = "toy";
  o.out_dir = dir.string();
  o.jobs = jobs;
  o.progress = false;
  return o;
}

json readStored(const fs::path& p) {
  std::ifstream f(p);
  return json::parse(f);
}

std::vector<ExperimentJob> squares(int n) {
  std::vector<ExperimentJob> jobs;
  for (int i = 0; i < n; ++i) jobs.push_back({"x" + std::to_string(i), {{"x", i}}, ""});
  return jobs;
}

json square(const json& in) {
  const int x = in.at("x").get<int>();
  return {{"y", x * x}, {"pid", static_cast<int>(::getpid())}};
}

TEST(ExperimentHarness, RunsEveryJobInAWorkerAndStoresEachResult) {
  const fs::path dir = scratch("store");
  ExperimentHarness h(options(dir));
  const auto r = h.run(squares(5), square);
  ASSERT_EQ(r.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    const json& j = r.at("x" + std::to_string(i));
    EXPECT_EQ(j.at("y").get<int>(), i * i);
    EXPECT_NE(j.at("pid").get<int>(), static_cast<int>(::getpid()));  // in a worker process
    EXPECT_TRUE(fs::exists(dir / "toy.runs" / ("x" + std::to_string(i) + ".json")));
  }
  EXPECT_EQ(h.ranCount(), 5u);
  EXPECT_EQ(h.resumedCount(), 0u);
  EXPECT_FALSE(h.interrupted());
  // Started again, nothing is run again: the stored results come back as they were.
  ExperimentHarness again(options(dir));
  const auto r2 = again.run(squares(7), square);
  EXPECT_EQ(again.resumedCount(), 5u);
  EXPECT_EQ(again.ranCount(), 2u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(r2.at("x" + std::to_string(i)), r.at("x" + std::to_string(i)));
  }
  EXPECT_EQ(r2.at("x6").at("y").get<int>(), 36);
  fs::remove_all(dir);
}

TEST(ExperimentHarness, AThrowingJobAndAKilledWorkerAreFailedJobsNotLostOnes) {
  const fs::path dir = scratch("fail");
  ExperimentHarness h(options(dir, 1));
  const auto r = h.run(squares(3), [](const json& in) -> json {
    const int x = in.at("x").get<int>();
    if (x == 1) throw InputError("bad job " + std::to_string(x));
    if (x == 2) ::kill(::getpid(), SIGKILL);
    return {{"y", x}};
  });
  EXPECT_EQ(r.at("x0").at("y").get<int>(), 0);
  EXPECT_EQ(r.at("x1").at("error").get<std::string>(), "bad job 1");
  EXPECT_NE(r.at("x2").at("error").get<std::string>().find("signal 9"), std::string::npos)
      << r.at("x2").dump();
  EXPECT_EQ(h.failedCount(), 2u);
  fs::remove_all(dir);
}

TEST(ExperimentHarness, BadKeysAndUnreadableStoredRunsAreNamed) {
  const fs::path dir = scratch("bad");
  {
    ExperimentHarness h(options(dir));
    EXPECT_THROW(h.run({{"a/b", {}, ""}}, square), InputError);
    EXPECT_THROW(h.run({{"a", {{"x", 1}}, ""}, {"a", {{"x", 2}}, ""}}, square), InputError);
  }
  std::ofstream(dir / "toy.runs" / "x0.json") << "{\"y\": 0, trunc";
  try {
    ExperimentHarness h(options(dir));
    FAIL() << "a stored run that does not parse was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x0.json"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// A stored run is reused only for the same inputs: run again under the same --out with another
// input (another library, another option) it is an error naming the file, not a stale result.
TEST(ExperimentHarness, AStoredRunOfOtherInputsIsAnErrorNotAResult) {
  const fs::path dir = scratch("inputs");
  {
    ExperimentHarness h(options(dir));
    h.run(squares(2), square);
  }
  const json stored = readStored(dir / "toy.runs" / "x1.json");
  EXPECT_EQ(stored.at("input"), json({{"x", 1}}));
  EXPECT_EQ(stored.at("result").at("y").get<int>(), 1);
  std::vector<ExperimentJob> changed = squares(2);
  changed[1].input["x"] = 5;
  ExperimentHarness again(options(dir));
  try {
    again.run(changed, square);
    FAIL() << "a run of other inputs was reused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x1.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("other inputs"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(ExperimentHarness, AnInterruptStopsTheWorkersAndKeepsWhatFinished) {
  const fs::path dir = scratch("interrupt");
  ExperimentHarness h(options(dir, 1));
  // The third job interrupts the harness as Ctrl-C would and waits to be stopped.
  const auto r = h.run(squares(5), [](const json& in) -> json {
    const int x = in.at("x").get<int>();
    if (x == 2) {
      ::kill(::getppid(), SIGINT);
      std::this_thread::sleep_for(std::chrono::seconds(30));
    }
    return {{"y", x}};
  });
  EXPECT_TRUE(h.interrupted());
  EXPECT_EQ(r.size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "toy.runs" / "x1.json"));
  EXPECT_FALSE(fs::exists(dir / "toy.runs" / "x2.json"));
  ExperimentHarness again(options(dir, 2));
  const auto all = again.run(squares(5), [](const json& in) { return json{{"y", in.at("x")}}; });
  EXPECT_FALSE(again.interrupted());
  EXPECT_EQ(again.resumedCount(), 2u);
  EXPECT_EQ(all.size(), 5u);
  fs::remove_all(dir);
}

// ---- the experiments through the CLI ----

using experiment_test::lines;
using experiment_test::readJson;
using experiment_test::readText;
using experiment_test::recordLibrary;

std::string toyRun(const std::string& name, const std::string& lib, const fs::path& out,
                   int jobs = 2, double max_time = 6.0) {
  return "experiment run " + name + " --library " + lib + " --track " + kTrack +
         " --seeds 1 --max-time " + std::to_string(max_time) + " --jobs " + std::to_string(jobs) +
         " --out " + out.string();
}

// The four files of a finished experiment, each in its format.
void expectReport(const fs::path& out, const std::string& name, size_t runs) {
  const json j = readJson(out / (name + ".json"));
  EXPECT_EQ(j.at("experiment"), name);
  EXPECT_EQ(j.at("scale"), "quick");
  ASSERT_EQ(j.at("runs").size(), runs) << j.dump(1);
  EXPECT_TRUE(j.at("finding_holds").is_boolean());
  const auto csv = lines(readText(out / (name + ".csv")));
  ASSERT_EQ(csv.size(), runs + 1);
  const size_t columns = std::count(csv[0].begin(), csv[0].end(), ',');
  for (const auto& l : csv) EXPECT_EQ(std::count(l.begin(), l.end(), ','), columns) << l;
  const std::string md = readText(out / (name + ".md"));
  EXPECT_EQ(md.rfind("# ", 0), 0u) << md;
  EXPECT_NE(md.find("| "), std::string::npos) << md;
  EXPECT_NE(md.find("**Finding"), std::string::npos) << md;
  EXPECT_NE(md.find(j.at("finding_holds").get<bool>() ? "holds**" : "does not hold**"),
            std::string::npos)
      << md;
  const std::string png = readText(out / (name + ".png"));
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_TRUE(fs::is_directory(out / (name + ".runs")));
}

TEST(ExperimentCli, ListNamesEveryExperimentAndBadNamesAreRefused) {
  const CliResult r = runCli("experiment list");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const Experiment* e : experiments()) {
    EXPECT_NE(r.out.find(std::string(e->name()) + " "), std::string::npos) << r.out;
  }
  const CliResult bad = runCli("experiment run no-such --out /tmp/x");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("k-sweep"), std::string::npos) << bad.out;
  const CliResult noLib = runCli("experiment run k-sweep --out /tmp/x");
  EXPECT_EQ(noLib.status, 2);
  EXPECT_NE(noLib.out.find("--library"), std::string::npos) << noLib.out;
  const CliResult scale = runCli("experiment run k-sweep --scale huge --out /tmp/x");
  EXPECT_EQ(scale.status, 2);
  EXPECT_NE(scale.out.find("--scale"), std::string::npos) << scale.out;
}

// k-sweep end to end, interrupted after its first stored run and resumed: the same report as
// an uninterrupted run, with --jobs 1 or 2, and the runs found done are not run again.
TEST(ExperimentCli, KSweepResumesAfterAnInterruptToTheUninterruptedResult) {
  const fs::path dir = scratch("ksweep");
  const std::string lib = recordLibrary(dir);
  const CliResult whole = runCli(toyRun("k-sweep", lib, dir / "whole"), false);
  ASSERT_EQ(whole.status, 0) << whole.out;
  expectReport(dir / "whole", "k-sweep", 7);

  const fs::path out = dir / "resumed";
  const std::string cmd = std::string("exec ") + EBBA_CLI + " " + toyRun("k-sweep", lib, out, 1) +
                          " > " + (dir / "log").string() + " 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Interrupted once a run is stored (each takes about a second).
  bool stored = false;
  for (int i = 0; i < 6000 && !stored; ++i) {
    std::error_code ec;
    for (const auto& f : fs::directory_iterator(out / "k-sweep.runs", ec)) {
      stored |= f.path().extension() == ".json";
    }
    if (!stored) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(stored);
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << readText(dir / "log");
  EXPECT_FALSE(fs::exists(out / "k-sweep.json"));
  const CliResult resumed = runCli(toyRun("k-sweep", lib, out, 2));
  ASSERT_EQ(resumed.status, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("found in"), std::string::npos) << resumed.out;
  expectReport(out, "k-sweep", 7);
  EXPECT_EQ(readJson(out / "k-sweep.json").at("runs").dump(),
            readJson(dir / "whole" / "k-sweep.json").at("runs").dump());
  EXPECT_EQ(readText(out / "k-sweep.csv"), readText(dir / "whole" / "k-sweep.csv"));
  fs::remove_all(dir);
}

// prioritization and fixed-vs-adaptive at a toy size: every preset for both configurators, and
// every kind of the comparison.
TEST(ExperimentCli, PrioritizationAndFixedVsAdaptiveRunEndToEnd) {
  const fs::path dir = scratch("prio");
  const std::string lib = recordLibrary(dir);
  const CliResult p = runCli(toyRun("prioritization", lib, dir / "out"), false);
  ASSERT_EQ(p.status, 0) << p.out;
  expectReport(dir / "out", "prioritization", 10);
  const json j = readJson(dir / "out" / "prioritization.json");
  EXPECT_TRUE(j.at("findings").contains("cbr"));
  EXPECT_TRUE(j.at("findings").contains("model"));
  std::set<std::string> seen;
  for (const json& r : j.at("runs")) {
    seen.insert(r.at("mode").get<std::string>() + " " + r.at("prioritization").get<std::string>());
    EXPECT_EQ(r.at("input").at("k").get<int>(), 5);
    // The configurators' options that change the result are part of the stored input, so a run
    // stored with another posterior or context exponent is not taken for this one.
    EXPECT_EQ(r.at("input").at("model_posterior"), "sparse");
    // Not given: the library's, and this one has none (eq. 5.2).
    EXPECT_EQ(r.at("input").at("context_exponent").get<double>(), 1.0);
    // And the merge rule and the follower's hold the runs used (`ebba run`'s defaults).
    EXPECT_EQ(r.at("input").at("merge"), "same-gait");
    EXPECT_EQ(r.at("input").at("follow_hold_cycles").get<double>(), 0.5);
  }
  EXPECT_EQ(seen.size(), 10u);

  const CliResult f = runCli(toyRun("fixed-vs-adaptive", lib, dir / "out", 2, 4.0), false);
  ASSERT_EQ(f.status, 0) << f.out;
  const json fj = readJson(dir / "out" / "fixed-vs-adaptive.json");
  std::set<std::string> kinds;
  for (const json& r : fj.at("runs")) kinds.insert(r.at("kind").get<std::string>());
  EXPECT_EQ(kinds, (std::set<std::string>{"default", "preset", "library", "cbr", "model"}));
  expectReport(dir / "out", "fixed-vs-adaptive", fj.at("runs").size());
  for (const json& r : fj.at("runs")) EXPECT_EQ(r.at("track"), "drc_step");
  // The stored runs are of 4 s: a run of other limits into the same folder is refused, naming
  // the stored file, instead of reporting them as its own.
  const CliResult other = runCli(toyRun("fixed-vs-adaptive", lib, dir / "out", 2, 5.0));
  EXPECT_EQ(other.status, 2) << other.out;
  EXPECT_NE(other.out.find("fixed-vs-adaptive.runs"), std::string::npos) << other.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ebba::app
