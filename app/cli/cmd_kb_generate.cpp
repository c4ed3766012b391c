// `ebba kb generate`: the automated behavior evaluation of thesis 4.4.2 (Figure 4.7): a behavior
// grid times procedural scenes, in N worker processes, resumable, into a behavior library.
// Registered as the command "kb generate"; `ebba kb` dispatches its `generate` subcommand here.
#include <cstdio>
#include <iostream>

#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/generation/knowledge_generation.h"
#include "core/input_error.h"

namespace ebba::app {
namespace {

const char* kUsage =
    "ebba kb generate --robot R --grid FILE.yaml --scenarios FILE.yaml --library FILE\n"
    "                 [--jobs N=1] [--seed N=0] [--label L=auto] [--setup S=sim]\n"
    "                 [--max-pairs N (0: all)] [--quiet]\n"
    "                 [--step S] [--iterations N] [--stepper quickstep|exact] (physics)\n"
    "  Evaluates every behavior of the grid (parameters, values per parameter, noise) in every\n"
    "  scene of the scenarios file (flat, slope, step, rough, gravel, blocks) for evaluation_s of\n"
    "  walking each, and stores the experiences (selection auto, operator 'generator', one\n"
    "  session per behavior-scene pair). Progress and the time left go to stderr. An interrupted\n"
    "  run (Ctrl-C, SIGTERM, a crash) continues where it stopped when started again; no pair is\n"
    "  stored twice. Formats: resources/generation/README.md\n"
    "  example: ebba kb generate --robot quadruped --grid resources/generation/"
    "quadruped_walk_grid.yaml\n"
    "           --scenarios resources/generation/scenarios.yaml --library q.ebba --jobs 4";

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
  o.physics = physicsArgs(args, "kb generate");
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
