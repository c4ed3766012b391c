// SlurmGeneration: `kb generate` beyond one machine. The pairs of a generation are split into
// shards (shardOf), each shard is one task of a Slurm job array that runs `ebba kb generate
// --shard I/N` into its own library in a shared directory; this driver submits the array with
// sbatch, follows it with squeue (scontrol or sacct for how a task ended), resubmits the tasks
// that failed or ran out of time (each resumes where it stopped), and merges the shards into the
// target library when all are complete. The thesis (4.4.2) ran more than ten simulator instances
// for its 43,000 experiences; on a cluster that is Slurm's job, not a scheduler of EBBA's own.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "app/generation/knowledge_generation.h"

namespace ebba::app {

struct SlurmOptions {
  int array = 10;          // shards, one array task each
  std::string partition;   // "" : the cluster's default partition
  std::string time_limit;  // per task, Slurm's format (HH:MM:SS, D-HH:MM:SS, ...); "" : default
  int cpus_per_task = 1;   // CPUs per task = worker processes of its `kb generate --jobs`
  bool dry_run = false;    // write and print the script; submit nothing
  std::string dir;         // the shared directory; "" : <library>.slurm
  int max_resubmits = 3;   // per shard, for failed, timed-out or lost tasks
  double poll_s = 10.0;    // squeue period
  // Node-local scratch for each task's library ("" : work in the shared directory). May name
  // variables of the task's environment ($TMPDIR, $SLURM_TMPDIR), expanded on the node.
  std::string scratch;
  std::vector<std::string> sbatch_args;  // more sbatch options (--account=..., --qos=...)
  // The command every task runs, without --shard, --jobs, --library and --progress-file:
  // the ebba binary's absolute path, "kb", "generate", and the generation's options.
  std::vector<std::string> task_command;
};

struct SlurmSummary {
  bool merged = false;       // every shard complete and merged into the library
  bool interrupted = false;  // the driver was stopped (the jobs go on)
  std::vector<int> gave_up;  // shards that failed more than max_resubmits times, or cancelled
  long long experiences_added = 0, experiences_skipped = 0;  // by the merge
  size_t pairs_total = 0, pairs_done = 0;
  std::vector<std::string> jobs;    // submitted job ids, this run and earlier ones
  long long experiences_total = 0;  // of this generation in the library after the merge
  // CPU time of the shards, every attempt (process and workers), from their progress files.
  double cpu_s = 0.0;
  double wall_s = 0.0, merge_s = 0.0;
};

class SlurmGeneration {
 public:
  // Checks the options (InputError naming the option) and loads the generation (robot, grid and
  // scenes: InputError naming file and line) to know its pairs before anything is submitted.
  SlurmGeneration(const GenerationOptions& generation, const SlurmOptions& slurm);

  int shards() const { return options_.array; }
  const std::string& dir() const { return dir_; }
  std::string scriptPath() const { return dir_ + "/generate.sbatch"; }
  std::string shardLibrary(int shard) const;
  std::string progressPath(int shard) const;
  std::string logPath(int shard) const;  // the task's output, appended by every attempt
  std::string statePath() const { return dir_ + "/jobs.json"; }

  // The sbatch script (what is written to scriptPath()).
  std::string script() const;

  // Writes the script into the directory; with dry_run prints it and stops there. Otherwise
  // submits, follows with progress on stderr, resubmits, and merges. A rerun after an
  // interruption follows the jobs still queued (jobs.json) and submits only what is missing.
  SlurmSummary run();

  // Which pairs of `shard` its library holds (experiences or the sidecar), of all it should.
  size_t shardPairsDone(int shard) const;

 private:
  GenerationOptions gen_;
  SlurmOptions options_;
  std::string dir_;
  std::vector<WorkUnit> units_;      // all pairs, unsharded
  std::vector<size_t> shard_pairs_;  // pairs per shard
  std::string robot_;
};

// "gen:" keys of the pairs a library (and its "<library>.generate-done" sidecar) holds for one
// operator, label and setup (what KnowledgeGeneration::doneKeys reads for its own library).
std::set<std::string> generatedKeys(const std::string& library, const std::string& robot,
                                    const std::string& setup, const std::string& operator_name,
                                    const std::string& label);

// Parses "I/N" (0 <= I < N); InputError naming --shard otherwise.
void parseShard(const std::string& text, int* index, int* count);

}  // namespace ebba::app
