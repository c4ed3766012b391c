// `kb generate --slurm` on a real Slurm: a single-node cluster started here in a temporary
// directory (tools/slurm-local-cluster.sh: munged with its own key, slurmctld and slurmd on a
// generated slurm.conf), a small generation as a 4-task job array, one task killed mid-run, and
// the merged library compared with a local `--jobs 2` run of the same grid.
//
// Needs root and Debian's munge, slurmctld, slurmd and slurm-client (./ebba.sh installs them).
// Without them the test is skipped, unless EBBA_REQUIRE_SLURM=1 (set by `./ebba.sh test` when
// root) makes that a failure.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "adaptation/knowledge_base.h"
#include "core/input_error.h"
#include "core/subprocess.h"
#include "generation_test_util.h"

namespace fs = std::filesystem;
using namespace ebba;

namespace {

using test::contentOf;
using test::readText;

std::string writeFile(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

// Why this machine cannot run the cluster, or "" if it can.
std::string missingForCluster() {
  if (::geteuid() != 0) return "not root";
  for (const char* tool : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "ss"}) {
    if (findExecutable(tool).empty() && findExecutable(std::string("/usr/sbin/") + tool).empty()) {
      return std::string("'") + tool + "' not installed";
    }
  }
  return "";
}

// Sessions in a library that is being written (0 while it is created).
size_t pairsIn(const std::string& library) {
  if (!fs::exists(library)) return 0;
  try {
    return contentOf(library).size();
  } catch (const InputError&) {
    return 0;  // the schema is not committed yet
  }
}

// The cluster of one test, stopped (daemons killed) whatever happens in the test.
class LocalCluster {
 public:
  explicit LocalCluster(const fs::path& dir) : dir_(dir) {}
  ~LocalCluster() { stop(); }
  // True when up; `log` gets the script's output.
  bool start(std::string* log) {
    const ProcessResult r = runProcess(
        {EBBA_SOURCE_DIR "/tools/slurm-local-cluster.sh", "start", dir_.string(), "--cpus", "2"},
        120);
    *log = r.out + r.err;
    started_ = true;
    if (!r.ok()) return false;
    ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
    return true;
  }
  void stop() {
    if (!started_) return;
    started_ = false;
    runProcess({EBBA_SOURCE_DIR "/tools/slurm-local-cluster.sh", "stop", dir_.string()}, 60);
  }
  std::string logs() const {
    std::string all;
    for (const char* f : {"log/slurmctld.log", "log/slurmd.log"}) {
      const std::string t = readText((dir_ / f).string());
      all +=
          std::string("--- ") + f + " (tail)\n" + t.substr(t.size() > 3000 ? t.size() - 3000 : 0);
    }
    return all;
  }

 private:
  fs::path dir_;
  bool started_ = false;
};

// Starts a command in its own process group with stdout+stderr to `log`.
pid_t startShell(const std::string& cmd, const std::string& log) {
  const std::string line = "exec " + cmd + " > " + log + " 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  return pid;
}

// The exit status, or -1 if it did not end within `seconds` (then it is killed).
int waitExit(pid_t pid, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (std::chrono::steady_clock::now() < until) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::kill(-pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

}  // namespace

TEST(SlurmCluster, JobArrayWithAKilledTaskMergesToTheLibraryOfALocalRun) {
  const std::string missing = missingForCluster();
  if (!missing.empty()) {
    const char* req = std::getenv("EBBA_REQUIRE_SLURM");
    if (req && std::string(req) == "1") FAIL() << "cannot start a Slurm cluster: " << missing;
    GTEST_SKIP() << "cannot start a Slurm cluster here: " << missing;
  }
  const fs::path dir =
      fs::temp_directory_path() / ("ebba_test_slurm_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  LocalCluster cluster(dir / "cluster");
  std::string log;
  ASSERT_TRUE(cluster.start(&log)) << log << cluster.logs();

  // 4 x 3 behaviors over 3 scenes = 36 pairs, 9 per shard, about 0.4 s each (quadruped).
  const std::string grid =
      writeFile(dir / "grid.yaml",
                "parameters:\n"
                "  step_length_z: {range: [0.06, 0.1], values: 4}\n"
                "  body_shift_z: {range: [0.41, 0.43], values: 3}\n"
                "velocity: [0.06, 0, 0]\nnoise: 0.1\nevaluation_s: 6\nwarmup_cycles: 0\nbase: " +
                    writeFile(dir / "base.yaml", "t_cycle: 2\n") + "\n");
  const std::string scenes = writeFile(dir / "scenes.yaml",
                                       "length: 4\nscenarios:\n  - {kind: flat}\n"
                                       "  - {kind: slope, angles_deg: [10]}\n"
                                       "  - {kind: rough, amplitude: 0.03, seeds: [1]}\n");
  const std::string common = std::string(EBBA_CLI) + " kb generate --robot quadruped --grid " +
                             grid + " --scenarios " + scenes + " --seed 5 --library ";
  const std::string merged = (dir / "merged.ebba").string();
  const std::string slurm_dir = (dir / "merged.slurm").string();
  const std::string driver_log = (dir / "driver.log").string();
  const pid_t driver = startShell(
      common + merged + " --slurm --array 4 --poll 0.5 --slurm-dir " + slurm_dir + " --time 10:00",
      driver_log);

  // Kill task 2 once it has stored a pair and before it has stored all of its 9: a crash in the
  // middle of a shard (SIGKILL of its ebba, whose pid its progress file names).
  const std::string shard2 = slurm_dir + "/shards/shard-002.ebba";
  const std::string progress2 = slurm_dir + "/progress/shard-002.json";
  bool killed = false;
  size_t pairs_when_killed = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (!killed && std::chrono::steady_clock::now() < until) {
    int status = 0;
    if (::waitpid(driver, &status, WNOHANG) == driver) {
      FAIL() << "the driver ended before task 2 could be killed:\n" << readText(driver_log);
    }
    const size_t pairs = pairsIn(shard2);
    if (pairs >= 1) {
      nlohmann::json p;
      try {
        p = nlohmann::json::parse(readText(progress2));
      } catch (const nlohmann::json::exception&) {
      }
      const long pid = p.is_object() ? p.value("pid", 0L) : 0L;
      ASSERT_GT(pid, 0) << readText(progress2);
      ASSERT_LT(pairs, 9u) << "shard 2 finished before it could be killed";
      ASSERT_EQ(::kill(static_cast<pid_t>(pid), SIGKILL), 0);
      killed = true;
      pairs_when_killed = pairs;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(killed) << readText(driver_log) << cluster.logs();

  // Meanwhile the same grid locally, 2 workers.
  const std::string local = (dir / "local.ebba").string();
  const ProcessResult lr =
      runProcess({EBBA_CLI, "kb", "generate", "--robot", "quadruped", "--grid", grid, "--scenarios",
                  scenes, "--seed", "5", "--jobs", "2", "--quiet", "--library", local},
                 600);
  ASSERT_TRUE(lr.ok()) << lr.out << lr.err;

  const int code = waitExit(driver, 600);
  const std::string out = readText(driver_log);
  ASSERT_EQ(code, 0) << out << cluster.logs();
  // The killed task was seen, resubmitted, and resumed where it stopped.
  EXPECT_NE(out.find("(shard 2) ended FAILED"), std::string::npos) << out;
  EXPECT_NE(out.find("resubmitting it to resume"), std::string::npos) << out;
  EXPECT_NE(out.find("all 4 shards complete"), std::string::npos) << out;
  const std::string shard_log = readText(slurm_dir + "/logs/shard-002.log");
  EXPECT_NE(shard_log.find(std::to_string(pairs_when_killed) + " done before"), std::string::npos)
      << shard_log;
  const auto state = nlohmann::json::parse(readText(slurm_dir + "/jobs.json"));
  EXPECT_EQ(state["per_shard"][2]["attempts"].get<int>(), 2) << state.dump();
  EXPECT_EQ(state["per_shard"][0]["attempts"].get<int>(), 1) << state.dump();
  EXPECT_EQ(state["jobs"].size(), 2u) << state.dump();

  // The merged library is the local run's: the same pairs, the same experiences per pair.
  const auto want = contentOf(local);
  EXPECT_GE(want.size(), 30u);
  EXPECT_EQ(contentOf(merged), want);
  EXPECT_EQ(adaptation::BehaviorLibrary::open(merged).integrityCheck(), "ok");
  auto lines = [](const std::string& f) {
    std::set<std::string> s;
    std::ifstream in(f);
    for (std::string l; std::getline(in, l);) s.insert(l);
    return s;
  };
  EXPECT_EQ(lines(merged + ".generate-done"), lines(local + ".generate-done"));

  // Run again: everything is complete, nothing is submitted, the merge adds nothing.
  const ProcessResult again = runProcess(
      {"/bin/sh", "-c", common + merged + " --slurm --array 4 --poll 0.5 --slurm-dir " + slurm_dir},
      300);
  EXPECT_TRUE(again.ok()) << again.out << again.err;
  EXPECT_NE(again.out.find("merged 0 experiences"), std::string::npos) << again.out;
  EXPECT_NE(again.err.find("4 shards complete before, 0 to submit"), std::string::npos)
      << again.err;
  EXPECT_EQ(contentOf(merged), want);
  cluster.stop();
  fs::remove_all(dir);
}
