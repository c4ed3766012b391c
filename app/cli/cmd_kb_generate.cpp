// `ebba kb generate`: the automated behavior evaluation of thesis 4.4.2 (Figure 4.7): a behavior
// grid times procedural scenes, in N worker processes, resumable, into a behavior library; one
// shard of it (--shard), or all shards as a Slurm job array (--slurm).
// Registered as the command "kb generate"; `ebba kb` dispatches its `generate` subcommand here.
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/generation/knowledge_generation.h"
#include "app/generation/slurm_generation.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "core/robot_description.h"
#include "core/text.h"

namespace ebba::app {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "ebba kb generate --robot R --grid FILE.yaml --scenarios FILE.yaml --library FILE\n"
    "                 [--jobs N=1] [--seed N=0] [--label L=auto] [--setup S=sim]\n"
    "                 [--max-pairs N (0: all)] [--quiet] [--progress-every S=1]\n"
    "                 [--shard I/N] [--progress-file FILE.json]\n"
    "                 [--physics robot|rigid] [--step S] [--iterations N] [--stepper "
    "quickstep|exact]\n"
    "                 [--servo-damping D] [--sor W] [--warm-start on|off]\n"
    "                 [--sweep-order creation|trunk] (physics: the robot's robot.yaml by default)\n"
    "                 [--perception sensed|ground-truth] [--perception-pose truth|odometry]\n"
    "                 [--edr-inhibition axes|corner] [--lift-guard S=0] [--lift-guard-margin "
    "M=0.02]\n"
    "                 [--attitude-gain K=0] [--gravity-com-rate R=1] [--controller FILE]\n"
    "                 (the controller every pair walks with: ebba walk --help)\n"
    "       ebba kb generate ... --library FILE --slurm [--array N=10] [--partition P]\n"
    "                 [--time HH:MM:SS] [--cpus-per-task C=1] [--slurm-dir DIR=FILE.slurm]\n"
    "                 [--max-resubmits N=3] [--poll S=10] [--sbatch-args=\"--opt=v ...\"]\n"
    "                 [--scratch NODE_DIR] [--dry-run]\n"
    "  Evaluates every behavior of the grid (parameters, values per parameter, noise) in every\n"
    "  scene of the scenarios file (flat, slope, descent, cross_slope, step, rough, gravel,\n"
    "  blocks) for evaluation_s of walking each, and stores the experiences (selection auto,\n"
    "  operator 'generator', one session per behavior-scene pair). Progress and the time left\n"
    "  go to stderr. An interrupted\n"
    "  run (Ctrl-C, SIGTERM, a crash) continues where it stopped when started again; no pair is\n"
    "  stored twice. Formats: resources/generation/README.md\n"
    "  --shard I/N evaluates only shard I of N (pair (behavior b, scene s) is in shard\n"
    "  (b + s) mod N: every shard the same work) into its own library; `ebba kb merge` of all N\n"
    "  shard libraries gives the library of one unsharded run.\n"
    "  --slurm runs the N shards as a Slurm job array: writes DIR/generate.sbatch, submits it\n"
    "  with sbatch, follows it with squeue (progress on stderr), resubmits tasks that failed or\n"
    "  timed out (they resume), and merges the shards into FILE when all are complete. DIR must\n"
    "  be on a file system every node sees, as must this ebba build. --dry-run only writes and\n"
    "  prints the script. --scratch (e.g. '$TMPDIR') has each task work on a node-local copy\n"
    "  of its library, copied back when it ends. Stopping the driver leaves the jobs running; the "
    "same command again\n"
    "  follows them and merges.\n"
    "  example: ebba kb generate --robot quadruped --grid resources/generation/"
    "quadruped_walk_grid.yaml\n"
    "           --scenarios resources/generation/scenarios.yaml --library q.ebba --jobs 4";

std::string absolute(const std::string& p) {
  return fs::absolute(p).lexically_normal().string();
}

std::string selfExecutable() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw InputError("kb generate: cannot find this ebba executable (/proc/self/exe)");
  return std::string(buf, static_cast<size_t>(n));
}

int runSlurm(Args& args, GenerationOptions o) {
  SlurmOptions s;
  s.array = static_cast<int>(args.integer("array", 10, 1, 100000));
  s.partition = args.str("partition", "");
  s.time_limit = args.str("time", "");
  s.cpus_per_task = static_cast<int>(args.integer("cpus-per-task", 1, 1, 256));
  s.dir = args.str("slurm-dir", "");
  s.scratch = args.str("scratch", "");
  s.max_resubmits = static_cast<int>(args.integer("max-resubmits", 3, 0, 100));
  s.poll_s = args.num("poll", 10.0, 0.2, 3600.0);
  {
    std::istringstream words(args.str("sbatch-args", ""));
    for (std::string w; words >> w;) s.sbatch_args.push_back(w);
  }
  s.dry_run = args.flag("dry-run");
  args.finish();
  if (!args.positional().empty()) {
    throw InputError("kb generate: unexpected argument '" + args.positional().front() + "'");
  }
  // What every task runs: this build, the inputs by absolute path, every setting explicit.
  s.task_command = {selfExecutable(), "kb", "generate", "--robot",
                    fs::exists(o.robot) ? absolute(o.robot) : o.robot};
  for (const auto& a : std::vector<std::string>{
           "--grid", absolute(o.grid_file), "--scenarios", absolute(o.scenarios_file), "--seed",
           std::to_string(o.seed), "--label", o.label, "--setup", o.setup}) {
    s.task_command.push_back(a);
  }
  for (const auto& a : physicsArgList(*o.physics)) s.task_command.push_back(a);
  for (const auto& a : perceptionArgList(o.evaluation)) s.task_command.push_back(a);
  for (const auto& a : controllerArgList(o.control)) s.task_command.push_back(a);
  o.library = absolute(o.library);
  SlurmGeneration slurm(o, s);
  const SlurmSummary r = slurm.run();
  if (s.dry_run) return 0;
  if (r.interrupted) return 130;
  if (!r.gave_up.empty()) {
    std::fprintf(stderr,
                 "kb generate: shards %s are not complete (see %s/logs); nothing merged. Run the "
                 "same command again to resubmit them.\n",
                 joinText(r.gave_up, ",").c_str(), slurm.dir().c_str());
    return 4;
  }
  const std::string jobs = joinText(r.jobs, ",");
  std::printf(
      "generated %zu pairs in %d shards on Slurm (jobs %s); merged %lld experiences into %s "
      "(%lld were there already) in %.1f s; the library holds %lld experiences of this "
      "generation; %.1f s in all, %.0f CPU-s in the shards (%.0f experiences per CPU-hour)\n",
      r.pairs_total, slurm.shards(), jobs.empty() ? "none needed" : jobs.c_str(),
      r.experiences_added, o.library.c_str(), r.experiences_skipped, r.merge_s, r.experiences_total,
      r.wall_s, r.cpu_s,
      r.cpu_s > 0 ? static_cast<double>(r.experiences_total) / (r.cpu_s / 3600.0) : 0.0);
  std::fflush(stdout);
  return 0;
}

int cmdKbGenerate(const std::vector<std::string>& argv) {
  Args args(argv, "kb generate");
  GenerationOptions o;
  o.robot = args.required("robot");
  o.grid_file = args.required("grid");
  o.scenarios_file = args.required("scenarios");
  o.library = args.required("library");
  o.jobs = static_cast<int>(args.integer("jobs", 1, 1, 256));
  const long long seed = args.integer("seed", 0, 0, (1LL << 53));
  if (seed < 0) throw InputError("kb generate: --seed must be >= 0");
  o.seed = static_cast<std::uint64_t>(seed);
  o.label = args.str("label", "auto");
  o.setup = args.str("setup", "sim");
  o.max_pairs = args.integer("max-pairs", 0, 0, 1000000000LL);
  if (o.max_pairs < 0) throw InputError("kb generate: --max-pairs must be >= 0");
  o.progress = !args.flag("quiet");
  o.progress_period_s = args.num("progress-every", 1.0, 0.1, 86400.0);
  // Every pair is walked at the robot's own physics (robot.yaml) with the options given over it.
  o.physics = physicsArgs(args, "kb generate")
                  .forRobot(loadRobotDescription(resolveRobotDir(o.robot)), "kb generate");
  perceptionArgs(args, "kb generate", o.evaluation);
  controllerArgs(args, "kb generate", o.control);
  const std::string shard = args.str("shard", "");
  if (!shard.empty()) parseShard(shard, &o.shard_index, &o.shard_count);
  o.progress_file = args.str("progress-file", "");
  if (args.flag("slurm")) {
    if (!shard.empty()) throw InputError("kb generate: --slurm makes the shards; drop --shard");
    if (!o.progress_file.empty()) {
      throw InputError(
          "kb generate: --slurm writes a progress file per shard; drop --progress-file");
    }
    return runSlurm(args, o);
  }
  args.finish();
  if (!args.positional().empty()) {
    throw InputError("kb generate: unexpected argument '" + args.positional().front() + "'");
  }
  KnowledgeGeneration gen(o);
  const GenerationSummary s = gen.run();
  std::printf(
      "generated %lld experiences in %zu pairs (%zu without experience, %zu failed); %zu of %zu "
      "pairs were done before; %.1f s; library %s%s\n",
      s.experiences, s.pairs_done, s.pairs_empty, s.pairs_failed, s.pairs_skipped, s.pairs_total,
      s.wall_s, o.library.c_str(), s.interrupted ? " (interrupted: run again to continue)" : "");
  std::fflush(stdout);
  if (s.interrupted) return 130;
  return s.pairs_failed > 0 ? 4 : 0;
}

}  // namespace

EBBA_COMMAND("kb generate",
             "automated behavior evaluation: a behavior grid x procedural scenes -> library",
             kUsage, cmdKbGenerate);

}  // namespace ebba::app
