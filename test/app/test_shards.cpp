// `kb generate --shard I/N` and `--slurm --dry-run`: the partition of the behavior x scene pairs
// (every pair in exactly one shard, the same work in every shard, independent of what is done),
// sharded runs that merge to the library of one unsharded run, and the job-array script.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "adaptation/knowledge_base.h"
#include "app/generation/knowledge_generation.h"
#include "app/generation/slurm_generation.h"
#include "cli_run.h"
#include "core/input_error.h"
#include "generation_test_util.h"

namespace fs = std::filesystem;
using namespace ebba;
using namespace ebba::app;

namespace {

fs::path tmpDir() {
  static const fs::path dir = [] {
    fs::remove_all(test::processTmpDir("ebba_test_shards_"));
    return test::processTmpDir("ebba_test_shards_");
  }();
  return dir;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path p = tmpDir() / name;
  std::ofstream(p) << text;
  return p.string();
}

using test::contentOf;
using test::readText;

// 3 x 3 behaviors over 3 scenes: 27 pairs of about 0.4 s each (quadruped, 6 s of walking at
// t_cycle 2 s: 3 cycles, the first discarded as it starts from standing).
struct SmallGrid {
  std::string grid = writeFile("grid.yaml",
                               "parameters:\n"
                               "  step_length_z: {range: [0.06, 0.1], values: 3}\n"
                               "  body_shift_z: {range: [0.41, 0.43], values: 3}\n"
                               "velocity: [0.06, 0, 0]\nnoise: 0.1\nevaluation_s: 6\n"
                               "warmup_cycles: 0\nbase: " +
                                   writeFile("base.yaml", "t_cycle: 2\n") + "\n");
  std::string scenes = writeFile("scenes.yaml",
                                 "length: 4\nscenarios:\n  - {kind: flat}\n"
                                 "  - {kind: slope, angles_deg: [10]}\n"
                                 "  - {kind: rough, amplitude: 0.03, seeds: [1]}\n");
  GenerationOptions options(int shard, int shards, const std::string& library) const {
    GenerationOptions o;
    o.robot = "quadruped";
    o.grid_file = grid;
    o.scenarios_file = scenes;
    o.library = library;
    o.seed = 3;
    o.shard_index = shard;
    o.shard_count = shards;
    return o;
  }
  std::string cli(const std::string& library) const {
    return "kb generate --robot quadruped --grid " + grid + " --scenarios " + scenes +
           " --seed 3 --library " + library;
  }
};

// A shell command line (not only ebba's arguments), its stdout and stderr together.
CliResult runShell(const std::string& cmd) {
  CliResult r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::set<std::string> linesOf(const std::string& file) {
  std::set<std::string> lines;
  std::ifstream in(file);
  for (std::string l; std::getline(in, l);) lines.insert(l);
  return lines;
}

}  // namespace

TEST(Shards, EveryPairIsInExactlyOneShardAndEveryShardHasTheSameWorkPerScene) {
  const SmallGrid g;
  const KnowledgeGeneration all(g.options(0, 1, (tmpDir() / "none.ebba").string()));
  ASSERT_EQ(all.units().size(), 27u);
  for (int n : {1, 2, 3, 4, 5, 7, 27, 40}) {
    std::map<std::string, int> seen;
    for (int i = 0; i < n; ++i) {
      const KnowledgeGeneration shard(g.options(i, n, (tmpDir() / "none.ebba").string()));
      std::map<size_t, size_t> per_scene;
      for (const auto& u : shard.units()) {
        ++seen[u.key];
        ++per_scene[u.scene];
        EXPECT_EQ(shardOf(u.behavior, u.scene, n), i);
      }
      // 9 behaviors per scene dealt over n shards: ceil or floor of 9/n of every scene.
      for (size_t s = 0; s < 3; ++s) {
        EXPECT_GE(per_scene[s], static_cast<size_t>(9 / n)) << n << " shards, scene " << s;
        EXPECT_LE(per_scene[s], static_cast<size_t>((9 + n - 1) / n)) << n << " shards";
      }
    }
    EXPECT_EQ(seen.size(), 27u) << n << " shards";
    for (const auto& u : all.units()) EXPECT_EQ(seen[u.key], 1) << n << " shards: " << u.key;
  }
  // The partition depends on the pairs alone: the same keys again (what resuming relies on).
  const KnowledgeGeneration again(g.options(1, 4, (tmpDir() / "other.ebba").string()));
  const KnowledgeGeneration first(g.options(1, 4, (tmpDir() / "none.ebba").string()));
  ASSERT_EQ(again.units().size(), first.units().size());
  for (size_t k = 0; k < again.units().size(); ++k) {
    EXPECT_EQ(again.units()[k].key, first.units()[k].key);
  }
}

TEST(Shards, BadShardOptionsAreRefusedByName) {
  const SmallGrid g;
  for (const char* bad : {"4/4", "1", "a/3", "-1/3", "1/0", "2/ 1"}) {
    const CliResult r = runCli(g.cli((tmpDir() / "bad.ebba").string()) + " --shard '" + bad + "'");
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--shard"), std::string::npos) << bad << ": " << r.out;
  }
  EXPECT_FALSE(fs::exists(tmpDir() / "bad.ebba"));
  int i = -1, n = -1;
  parseShard(" 3 / 8 ", &i, &n);
  EXPECT_EQ(i, 3);
  EXPECT_EQ(n, 8);
  EXPECT_THROW(parseShard("8/8", &i, &n), InputError);
}

// The unsharded run of SmallGrid (made once per test process).
const std::string& wholeRun() {
  static const std::string whole = [] {
    const std::string lib = (tmpDir() / "whole.ebba").string();
    const CliResult r = runCli(SmallGrid().cli(lib) + " --jobs 2 --quiet");
    EXPECT_EQ(r.status, 0) << r.out;
    return lib;
  }();
  return whole;
}

TEST(Shards, MergedShardsGiveTheLibraryOfOneUnshardedRun) {
  const SmallGrid g;
  const std::string whole = wholeRun();
  const auto expected = contentOf(whole);
  ASSERT_GE(expected.size(), 20u);  // most of the 27 pairs give experiences
  for (int n : {2, 3}) {
    std::vector<std::string> shards;
    for (int i = 0; i < n; ++i) {
      const std::string lib =
          (tmpDir() / ("s" + std::to_string(n) + "_" + std::to_string(i) + ".ebba")).string();
      const std::string progress = lib + ".json";
      const CliResult r = runCli(g.cli(lib) + " --shard " + std::to_string(i) + "/" +
                                 std::to_string(n) + " --progress-file " + progress);
      ASSERT_EQ(r.status, 0) << r.out;
      EXPECT_NE(r.out.find("shard " + std::to_string(i) + "/" + std::to_string(n) + " has"),
                std::string::npos)
          << r.out;
      // The progress file says what the shard did, and that it is complete.
      const std::string p = readText(progress);
      EXPECT_NE(p.find("\"state\":\"complete\""), std::string::npos) << p;
      EXPECT_NE(p.find("\"shard\":" + std::to_string(i)), std::string::npos) << p;
      shards.push_back(lib);
    }
    const std::string merged = (tmpDir() / ("merged" + std::to_string(n) + ".ebba")).string();
    std::string cmd = "kb merge --into " + merged;
    for (const auto& s : shards) cmd += " " + s;
    ASSERT_EQ(runCli(cmd).status, 0);
    EXPECT_EQ(contentOf(merged), expected) << n << " shards";
    // The pairs without experience: the shards' sidecars together are the whole run's.
    std::set<std::string> empty;
    for (const auto& s : shards) {
      for (const auto& l : linesOf(s + ".generate-done")) empty.insert(l);
    }
    EXPECT_EQ(empty, linesOf(whole + ".generate-done"));
  }
}

TEST(Slurm, DryRunWritesTheArrayScriptAndSubmitsNothing) {
  const SmallGrid g;
  const std::string lib = (tmpDir() / "dry.ebba").string();
  const std::string dir = (tmpDir() / "dry-slurm").string();
  // No Slurm tools on PATH: a dry run needs none.
  const CliResult dry =
      runShell("env PATH=/nonexistent " + std::string(EBBA_CLI) + " " + g.cli(lib) +
               " --slurm --array 4 --partition batch --time 2:00:00 --cpus-per-task 2 "
               "--slurm-dir " +
               dir + " --sbatch-args='--qos=long --account=lab' --dry-run");
  ASSERT_EQ(dry.status, 0) << dry.out;
  const std::string script = readText(dir + "/generate.sbatch");
  EXPECT_NE(dry.out.find(script.substr(0, 200)), std::string::npos) << dry.out;
  for (const char* want :
       {"#SBATCH --array=0-3\n", "#SBATCH --cpus-per-task=2\n", "#SBATCH --time=2:00:00\n",
        "#SBATCH --partition=batch\n", "#SBATCH --qos=long\n", "#SBATCH --account=lab\n",
        "--shard \"$i/4\"", "--jobs \"${SLURM_CPUS_PER_TASK:-1}\"", "'--seed' '3'",
        "not submitted (--dry-run)", "27 behavior x scene pairs"}) {
    EXPECT_NE((script + dry.out).find(want), std::string::npos) << want << "\n" << script;
  }
  EXPECT_FALSE(fs::exists(lib));
  EXPECT_FALSE(fs::exists(dir + "/jobs.json"));
  // bash accepts it.
  EXPECT_EQ(std::system(("bash -n " + dir + "/generate.sbatch").c_str()), 0);
}

// Every task walks with the physics of the run that submitted it (and so keys its pairs alike).
TEST(Slurm, TasksGetThePhysicsOfTheRun) {
  const SmallGrid g;
  const std::string lib = (tmpDir() / "dry-phys.ebba").string();
  const std::string dir = (tmpDir() / "dry-phys-slurm").string();
  const CliResult dry =
      runShell("env PATH=/nonexistent " + std::string(EBBA_CLI) + " " + g.cli(lib) +
               " --servo-damping 30 --warm-start on --iterations 10 --sweep-order trunk --slurm "
               "--array 2 --slurm-dir " +
               dir + " --dry-run");
  ASSERT_EQ(dry.status, 0) << dry.out;
  const std::string script = readText(dir + "/generate.sbatch");
  for (const char* want : {"'--warm-start' 'on'", "'--iterations' '10'", "'--servo-damping' '30'",
                           "'--sweep-order' 'trunk'"})
    EXPECT_NE(script.find(want), std::string::npos) << want << "\n" << script;
}

TEST(Slurm, BadOptionsAreRefusedBeforeAnythingIsSubmitted) {
  const SmallGrid g;
  const std::string lib = (tmpDir() / "refused.ebba").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--slurm --time soon --dry-run", "--time"},
      {"--slurm --array 0 --dry-run", "--array"},
      {"--slurm --partition 'a b' --dry-run", "--partition"},
      {"--slurm --cpus-per-task 0 --dry-run", "--cpus-per-task"},
      {"--slurm --shard 1/2 --dry-run", "--shard"},
      {"--slurm --max-pairs 3 --dry-run", "--max-pairs"},
      {"--slurm --sbatch-args=qos --dry-run", "--sbatch-args"},
      {"--slurm --poll 0 --dry-run", "--poll"},
      {"--slurm --scratch '/tmp/a b' --dry-run", "--scratch"},
  };
  for (const auto& [opts, name] : cases) {
    const CliResult r = runCli(g.cli(lib) + " " + opts);
    EXPECT_EQ(r.status, 2) << opts << ": " << r.out;
    EXPECT_NE(r.out.find(name), std::string::npos) << opts << ": " << r.out;
  }
  // Without sbatch on PATH a real submission says what is missing.
  const CliResult none =
      runShell("env PATH=/nonexistent " + std::string(EBBA_CLI) + " " + g.cli(lib) + " --slurm");
  EXPECT_EQ(none.status, 2) << none.out;
  EXPECT_NE(none.out.find("slurm-client"), std::string::npos) << none.out;
  EXPECT_FALSE(fs::exists(lib));
}

TEST(Slurm, ScratchTasksWorkOnANodeLocalCopyAndCopyItBackEvenWhenStopped) {
  // The array script run by hand, as Slurm would run each task (its environment variables).
  const SmallGrid g;
  const std::string lib = (tmpDir() / "scratch.ebba").string();
  const std::string dir = (tmpDir() / "scratch-slurm").string();
  const std::string node = (tmpDir() / "node-tmp").string();
  fs::create_directories(node);
  const CliResult dry = runShell("NODE_TMP=" + node + " " + std::string(EBBA_CLI) + " " +
                                 g.cli(lib) + " --slurm --array 3 --slurm-dir " + dir +
                                 " --scratch '$NODE_TMP/ebba' --dry-run > /dev/null");
  ASSERT_EQ(dry.status, 0) << dry.out;
  const std::string script = dir + "/generate.sbatch";
  ASSERT_EQ(std::system(("bash -n " + script).c_str()), 0);
  auto task = [&](int i) {
    return "env NODE_TMP=" + node + " SLURM_ARRAY_TASK_ID=" + std::to_string(i) +
           " SLURM_JOB_ID=77 SLURM_CPUS_PER_TASK=1 bash " + script;
  };
  const std::string shard0 = dir + "/shards/shard-000.ebba";
  const std::string local0 = node + "/ebba/ebba-kb-77-000/shard-000.ebba";
  // Task 0 stopped by SIGTERM (Slurm's time limit) once it has stored a pair on the node.
  const std::string log0 = (tmpDir() / "scratch-task0.log").string();
  const pid_t t0 = ::fork();
  if (t0 == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + task(0) + " > " + log0 + " 2>&1").c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  size_t on_node = 0;
  for (int k = 0; k < 600 && on_node == 0; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    try {
      if (fs::exists(local0)) on_node = contentOf(local0).size();
    } catch (const InputError&) {
      // created, schema not committed yet
    }
  }
  ASSERT_GT(on_node, 0u) << readText(log0);
  EXPECT_FALSE(fs::exists(shard0)) << "the shard works on the node, not in the shared directory";
  ::kill(t0, SIGTERM);
  int status = 0;
  ::waitpid(t0, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << readText(log0);
  EXPECT_EQ(WEXITSTATUS(status), 130) << readText(log0);
  // Copied back with what it had stored; the node's copy is gone.
  ASSERT_TRUE(fs::exists(shard0)) << readText(log0);
  const size_t copied = contentOf(shard0).size();
  EXPECT_GE(copied, on_node);
  EXPECT_FALSE(fs::exists(node + "/ebba/ebba-kb-77-000"));
  // Every task to the end (task 0 resumes from the copy), then the merge: the whole run.
  for (int i = 0; i < 3; ++i) {
    const CliResult r = runShell(task(i));
    ASSERT_EQ(r.status, 0) << r.out;
    if (i == 0) {
      EXPECT_NE(r.out.find(std::to_string(copied) + " done before"), std::string::npos) << r.out;
    }
  }
  const std::string merged = (tmpDir() / "scratch-merged.ebba").string();
  ASSERT_EQ(runCli("kb merge --into " + merged + " " + dir + "/shards/shard-000.ebba " + dir +
                   "/shards/shard-001.ebba " + dir + "/shards/shard-002.ebba")
                .status,
            0);
  EXPECT_EQ(contentOf(merged), contentOf(wholeRun()));
}
