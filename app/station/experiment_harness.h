// The experiment harness of `ebba experiment run NAME`: runs an experiment's jobs in worker
// processes (one process per job, so that no run sees another's state and results do not depend
// on --jobs), stores every finished job's result under DIR/NAME.runs/ at once, and skips the jobs
// found there when started again: an interrupted experiment resumes where it stopped.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ebba::app {

// One unit of work: a key that names it uniquely and stably (what resuming matches; letters,
// digits, '-', '_', '.', '=' only), what the worker needs to run it, and a label for progress.
struct ExperimentJob {
  std::string key;
  nlohmann::json input;
  std::string label;
};

// What a worker returns. A result with "error" (string) is a failed job: stored like any other,
// reported, and counted by failedCount(); a killed worker gives one as well.
using ExperimentJobRunner = std::function<nlohmann::json(const nlohmann::json& input)>;
// One line of progress for a finished job ("overall 61.2 %, completed").
using ExperimentJobSummary = std::function<std::string(const nlohmann::json& result)>;

struct HarnessOptions {
  std::string name;      // the experiment's name: DIR/NAME.runs/
  std::string out_dir;   // DIR; empty: results are kept in memory only (nothing resumes)
  int jobs = 1;          // worker processes, 1..256
  bool progress = true;  // one line per finished job on stderr, with the time left
};

class ExperimentHarness {
 public:
  // Creates DIR/NAME.runs/ (InputError naming the folder if it cannot) and reads the results
  // stored there; a stored file that does not parse is an error naming it (never skipped in
  // silence, never overwritten).
  explicit ExperimentHarness(const HarnessOptions& options);

  // Runs every job whose key has no stored result, `jobs` at a time, and stores each result as
  // it finishes, with the job's input, as {"input", "result"} (written under a temporary name,
  // then renamed: a result is there whole or not at all). A stored result of other inputs is an
  // InputError naming its file. Stops cleanly on SIGINT/SIGTERM: running workers are stopped, their
  // jobs are not stored, and interrupted() is true. Returns the results of all the given jobs,
  // stored before or now, by key. InputError for a key given twice or not of the allowed
  // characters.
  std::map<std::string, nlohmann::json> run(const std::vector<ExperimentJob>& jobs,
                                            const ExperimentJobRunner& runner,
                                            const ExperimentJobSummary& summary = {});

  bool interrupted() const { return interrupted_; }
  // Jobs run by this process, and those found stored (over every run() call).
  size_t ranCount() const { return ran_; }
  size_t resumedCount() const { return resumed_; }
  // Results with "error" among those run() returned.
  size_t failedCount() const { return failed_; }
  const std::string& runsDir() const { return runs_dir_; }

 private:
  void store(const std::string& key, const nlohmann::json& input, const nlohmann::json& result);

  HarnessOptions options_;
  std::string runs_dir_;
  std::map<std::string, nlohmann::json> stored_;
  bool interrupted_ = false;
  size_t ran_ = 0, resumed_ = 0, failed_ = 0;
};

}  // namespace ebba::app
