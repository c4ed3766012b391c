// KnowledgeGeneration: the automated behavior evaluation framework of thesis 4.4.2 (Figure 4.7):
// every behavior of a BehaviorGenerator is evaluated in every scene of a ScenarioGenerator by N
// worker processes, into one behavior library, resumable without storing a pair twice.
#pragma once

#include <csignal>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "adaptation/experience.h"
#include "adaptation/knowledge_base.h"
#include "app/generation/behavior_generator.h"
#include "app/generation/scenario_generator.h"
#include "app/station/evaluation_pipeline.h"
#include "app/station/scenario.h"
#include "control/walking_controller.h"
#include "sim/world.h"

namespace ebba::app {

struct GenerationOptions {
  std::string robot;           // name or robot file
  std::string grid_file;       // BehaviorGenerator YAML
  std::string scenarios_file;  // ScenarioGenerator YAML
  std::string library;         // created from the robot's shipped configuration if missing
  int jobs = 1;                // worker processes
  std::uint64_t seed = 0;      // grid noise and simulation (sensor noise) seed
  std::string label = "auto";  // knowledge-base label (selection is Auto)
  std::string setup = "sim";
  std::string operator_name = "generator";
  bool progress = true;  // progress and time left on stderr
  double progress_period_s = 1.0;
  long long max_pairs = 0;  // stop after this many pairs of this run (0: all); tests, benchmarks
  // Step, solver and iterations of every evaluation; unset, the robot's own (sim::robotPhysics).
  std::optional<sim::PhysicsParams> physics;
  EvaluationOptions evaluation;  // the self-evaluation of every pair (perception)
  // The walking controller's options beyond the thesis (ebba walk: the EDR's inhibition rule,
  // the lift guard) every pair is walked with; the thesis' controller by default. A library is
  // best generated with the controller it is run with.
  control::ControllerOptions control;
  // Sharding: this run evaluates shard `shard_index` of `shard_count` (shardOf) into its own
  // library; the shards' libraries merged give the library of one unsharded run.
  int shard_index = 0, shard_count = 1;
  // When set, the run's progress as one JSON object, replaced atomically every progress period
  // and at the end (what `kb generate --slurm` reads off every shard while it runs).
  std::string progress_file;
};

// The shard of behavior `behavior` in scene `scene` among `count` shards: (behavior + scene) mod
// count. Every scene's behaviors are dealt round-robin, each scene from its own offset, so every
// shard gets the same number of pairs of every scene (within one), hence the same work, and the
// partition depends only on the grid and the scenes, not on what is done already.
int shardOf(size_t behavior, size_t scene, int count);

// One evaluation: behavior `behavior` in scene `scene`. The key is its session name in the
// library, "gen:<label>:<hash of behavior, scene track and evaluation settings>:<scene>": equal
// content gives an equal key, so a resumed (or extended) run recognizes what is done.
struct WorkUnit {
  size_t behavior = 0, scene = 0;
  std::string key;
};

// What evaluating one pair gave.
struct PairResult {
  std::vector<adaptation::Experience> experiences;  // tagged, ready to store
  bool tipped = false, left_scene = false, diverged = false, aborted = false;
  double sim_s = 0.0;
};

struct GenerationSummary {
  size_t pairs_total = 0;     // behaviors x scenes (of this shard)
  size_t pairs_skipped = 0;   // done by an earlier run
  size_t pairs_done = 0;      // evaluated and committed by this run
  size_t pairs_empty = 0;     // of those, pairs without any experience (fell at once, ...)
  size_t pairs_failed = 0;    // a worker error (not committed: a rerun tries again)
  long long experiences = 0;  // stored by this run
  bool interrupted = false;   // SIGINT/SIGTERM
  double wall_s = 0.0;
};

class KnowledgeGeneration {
 public:
  // Loads the robot, the grid and the scenarios (InputError naming file and line on mistakes).
  explicit KnowledgeGeneration(const GenerationOptions& options);

  const GenerationOptions& options() const { return options_; }
  const BehaviorGenerator& behaviors() const { return generator_; }
  const ScenarioGenerator& scenes() const { return scenes_; }
  // Every pair of this shard in its deterministic order: behavior-major (the outer loop of
  // Figure 4.7), each behavior in every scene.
  const std::vector<WorkUnit>& units() const { return units_; }

  // Keys of the pairs already done: a session of this operator and label in the library, or a
  // line in the sidecar file (pairs that gave no experience).
  std::set<std::string> doneKeys() const;
  // Evaluates one pair in this process; stops early (aborted, nothing to store) once `*stop`.
  PairResult evaluate(const WorkUnit& unit, const volatile std::sig_atomic_t* stop = nullptr) const;
  // Makes a pair done: its experiences in one storeAll transaction, or, for none, its key
  // appended (and fsync'd) to the sidecar.
  void commit(adaptation::BehaviorLibrary& library, const WorkUnit& unit,
              const PairResult& result) const;

  // The whole run: creates the library if needed, takes the library's generate lock (one run
  // per library at a time), skips the pairs done, forks `jobs` workers fed from a queue, prints
  // progress, and stops the workers cleanly on SIGINT/SIGTERM (the pair in progress is dropped).
  GenerationSummary run();

  // "<library>.generate-done": the append-only keys of pairs that gave no experience.
  std::string sidecarPath() const { return options_.library + ".generate-done"; }
  std::string lockPath() const { return options_.library + ".generate-lock"; }

 private:
  GenerationOptions options_;
  Scenario base_;  // robot (the track is replaced per scene)
  control::BehaviorSchema schema_;
  BehaviorGenerator generator_;
  ScenarioGenerator scenes_;
  std::vector<control::Behavior> behaviors_;
  std::vector<WorkUnit> units_;
};

}  // namespace ebba::app
