// Running another program and reading what it printed: the Slurm client tools (sbatch, squeue,
// scontrol, sacct) that `kb generate --slurm` drives. No shell is involved, so no argument is
// ever split or expanded.
#pragma once

#include <string>
#include <vector>

namespace ebba {

struct ProcessResult {
  int exit_code = -1;      // the program's exit status; 128 + signal when killed; 127 not found
  bool timed_out = false;  // killed after the timeout
  std::string out, err;    // what it wrote to stdout and stderr
  bool ok() const { return exit_code == 0 && !timed_out; }
};

// Runs argv[0] (looked up on PATH) with the arguments, stdin from /dev/null, and waits for it at
// most `timeout_s` seconds (then SIGKILL). Never throws for the program's own failures.
ProcessResult runProcess(const std::vector<std::string>& argv, double timeout_s = 60.0);

// The full path of `name` on PATH, or "" if there is none (a name with a '/' is checked as is).
std::string findExecutable(const std::string& name);

}  // namespace ebba
