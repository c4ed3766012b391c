#include "app/generation/slurm_generation.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/station/experience_recorder.h"
#include "core/fd_io.h"
#include "core/input_error.h"
#include "core/number_text.h"
#include "core/subprocess.h"
#include "core/text.h"

namespace ebba::app {
namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onDriverStop(int) {
  g_stop = 1;
}

// One argument for bash, in single quotes (a quote inside closes, escapes and reopens).
std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t b = 0;
  while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  return s.substr(b);
}

std::string firstLine(const std::string& s) {
  const std::string t = trim(s);
  return t.substr(0, t.find('\n'));
}

// The distinct job ids of the tasks ("job_task") in `tasks`, comma-separated, "" for none.
std::string jobIds(const std::vector<std::string>& tasks) {
  std::set<std::string> ids;
  for (const auto& t : tasks) {
    if (!t.empty()) ids.insert(t.substr(0, t.find('_')));
  }
  return joinText(ids, ",");
}

// The array tasks of the jobs `ids` still in the queue ("job_task" -> state), from squeue.
// False (with the reason in *error) when squeue fails; jobs the controller has forgotten are
// not an error but simply not in the queue.
bool queuedTasks(const std::string& ids, std::map<std::string, std::string>* queued,
                 std::string* error) {
  queued->clear();
  if (ids.empty()) return true;
  const ProcessResult q = runProcess({"squeue", "-h", "-r", "-o", "%i|%T", "-j", ids}, 60);
  if (!q.ok() && q.err.find("Invalid job id") == std::string::npos) {
    *error = "exit " + std::to_string(q.exit_code) + ": " + firstLine(q.err + q.out);
    return false;
  }
  std::istringstream lines(q.out);
  for (std::string line; std::getline(lines, line);) {
    const auto bar = line.find('|');
    if (bar != std::string::npos) (*queued)[trim(line.substr(0, bar))] = trim(line.substr(bar + 1));
  }
  return true;
}

// The digits of a shard number in file names: every shard of a run has the same width.
int shardWidth(int shards) {
  int w = 1;
  for (int n = shards - 1; n >= 10; n /= 10) ++w;
  return std::max(w, 3);
}

std::string padded(int shard, int width) {
  std::string s = std::to_string(shard);
  return std::string(width > static_cast<int>(s.size()) ? width - s.size() : 0, '0') + s;
}

// What the driver remembers between its runs (jobs.json): the submitted jobs and, per shard,
// its attempts and the job that runs it.
struct DriverState {
  std::vector<std::string> jobs;
  std::vector<int> attempts;
  std::vector<std::string> shard_job;  // "" : not submitted (or ended)
  std::vector<bool> given_up;
};

DriverState loadState(const std::string& path, int shards) {
  DriverState s;
  s.attempts.assign(shards, 0);
  s.shard_job.assign(shards, "");
  s.given_up.assign(shards, false);
  std::ifstream in(path);
  if (!in) return s;
  nlohmann::json j;
  try {
    in >> j;
    if (j.value("shards", -1) != shards) {
      throw InputError(path, 0,
                       "was written for " + std::to_string(j.value("shards", -1)) +
                           " shards, this run has " + std::to_string(shards) +
                           " (use the same --array, or another --slurm-dir)");
    }
    for (const auto& id : j.at("jobs")) s.jobs.push_back(id.get<std::string>());
    const auto& per = j.at("per_shard");
    for (int i = 0; i < shards && i < static_cast<int>(per.size()); ++i) {
      s.attempts[i] = per[i].at("attempts").get<int>();
      s.shard_job[i] = per[i].at("job").get<std::string>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, std::string("not a driver state file: ") + e.what());
  }
  return s;
}

void saveState(const std::string& path, const DriverState& s) {
  nlohmann::json j;
  j["shards"] = s.attempts.size();
  j["jobs"] = s.jobs;
  j["per_shard"] = nlohmann::json::array();
  for (size_t i = 0; i < s.attempts.size(); ++i) {
    j["per_shard"].push_back({{"attempts", s.attempts[i]}, {"job", s.shard_job[i]}});
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(1) << "\n";
    if (!out) throw InputError(tmp, 0, std::string("cannot write: ") + std::strerror(errno));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    throw InputError(path, 0, std::string("cannot replace: ") + std::strerror(errno));
  }
}

// A shard's progress file, or an empty object while it has none (not started, unreadable).
nlohmann::json readProgress(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json::object();
  try {
    nlohmann::json j;
    in >> j;
    return j.is_object() ? j : nlohmann::json::object();
  } catch (const nlohmann::json::exception&) {
    return nlohmann::json::object();
  }
}

// How a task that left the queue ended: "COMPLETED", "FAILED", "TIMEOUT", "CANCELLED", ...,
// from scontrol (which keeps ended jobs for MinJobAge) or sacct (where accounting is
// configured); "" if neither knows it any more.
std::string endState(const std::string& task_id) {
  const ProcessResult sc = runProcess({"scontrol", "-o", "show", "job", task_id}, 30);
  if (sc.ok()) {
    static const std::regex state(R"(JobState=(\S+))");
    std::smatch m;
    if (std::regex_search(sc.out, m, state)) return m[1];
  }
  const ProcessResult sa =
      runProcess({"sacct", "-X", "-n", "-P", "-o", "State", "-j", task_id}, 30);
  if (sa.ok()) {
    const std::string s = firstLine(sa.out);
    if (!s.empty()) return s.substr(0, s.find(' '));  // "CANCELLED by 0"
  }
  return "";
}

}  // namespace

void parseShard(const std::string& text, int* index, int* count) {
  static const std::regex form(R"(^\s*(\d{1,9})\s*/\s*(\d{1,9})\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) {
    throw InputError("kb generate: --shard expects I/N (shard I of N, 0 <= I < N), got '" + text +
                     "'");
  }
  const int i = std::stoi(m[1]), n = std::stoi(m[2]);
  if (n < 1 || i >= n) {
    throw InputError("kb generate: --shard " + text + ": expected 0 <= I < N and N >= 1");
  }
  *index = i;
  *count = n;
}

std::set<std::string> generatedKeys(const std::string& library, const std::string& robot,
                                    const std::string& setup, const std::string& operator_name,
                                    const std::string& label) {
  std::set<std::string> done;
  if (fs::exists(library)) {
    const auto lib = adaptation::BehaviorLibrary::open(library, robot);
    adaptation::ExperienceFilter f;
    f.setup = setup;
    f.operator_name = operator_name;
    f.label = label;
    for (const auto& e : lib.experiences(f)) done.insert(e.session);
  }
  std::ifstream side(library + ".generate-done");
  // A line cut short by a crash is no key of a unit, so it matches nothing.
  for (std::string line; std::getline(side, line);) done.insert(line);
  return done;
}

SlurmGeneration::SlurmGeneration(const GenerationOptions& generation, const SlurmOptions& slurm)
    : gen_(generation), options_(slurm) {
  if (gen_.shard_count != 1) throw InputError("kb generate: --slurm makes the shards; no --shard");
  if (gen_.max_pairs != 0) throw InputError("kb generate: --slurm runs every pair; no --max-pairs");
  if (options_.array < 1 || options_.array > 100000) {
    throw InputError("kb generate: --array must be between 1 and 100000");
  }
  if (options_.cpus_per_task < 1 || options_.cpus_per_task > 256) {
    throw InputError("kb generate: --cpus-per-task must be between 1 and 256");
  }
  if (options_.max_resubmits < 0 || options_.max_resubmits > 100) {
    throw InputError("kb generate: --max-resubmits must be between 0 and 100");
  }
  if (!(options_.poll_s >= 0.2 && options_.poll_s <= 3600)) {
    throw InputError("kb generate: --poll must be between 0.2 and 3600 s");
  }
  static const std::regex time_form(R"(^(\d+-)?\d+(:\d{1,2}){0,2}$|^(UNLIMITED|INFINITE)$)");
  if (!options_.time_limit.empty() && !std::regex_match(options_.time_limit, time_form)) {
    throw InputError("kb generate: --time '" + options_.time_limit +
                     "' is not a Slurm time (MM, HH:MM:SS, D-HH:MM:SS, ...)");
  }
  static const std::regex name_form(R"(^[A-Za-z0-9_.,-]+$)");
  if (!options_.partition.empty() && !std::regex_match(options_.partition, name_form)) {
    throw InputError("kb generate: --partition '" + options_.partition +
                     "' is not a partition name");
  }
  for (const auto& a : options_.sbatch_args) {
    if (a.rfind("--", 0) != 0 || a.find('\n') != std::string::npos) {
      throw InputError("kb generate: --sbatch-args: '" + a +
                       "' is not an sbatch option (--name=value)");
    }
  }
  static const std::regex scratch_form(R"(^[A-Za-z0-9_./${}-]+$)");
  if (!options_.scratch.empty() && !std::regex_match(options_.scratch, scratch_form)) {
    throw InputError("kb generate: --scratch '" + options_.scratch +
                     "': a path on the node (letters, digits, _ . / - and $VARIABLES only)");
  }
  if (options_.task_command.empty()) throw InputError("kb generate: no task command");
  // The unsharded generation: its pairs (and the input checks) before anything is submitted.
  const KnowledgeGeneration all(gen_);
  units_ = all.units();
  robot_ = loadScenario(gen_.robot, "flat").robot->name;
  if (static_cast<size_t>(options_.array) > units_.size()) {
    std::fprintf(stderr, "kb generate: --array %d is more than the %zu pairs; using %zu tasks\n",
                 options_.array, units_.size(), units_.size());
    options_.array = static_cast<int>(std::max<size_t>(units_.size(), 1));
  }
  shard_pairs_.assign(options_.array, 0);
  for (const auto& u : units_) ++shard_pairs_[shardOf(u.behavior, u.scene, options_.array)];
  dir_ = options_.dir.empty() ? gen_.library + ".slurm" : options_.dir;
  dir_ = fs::absolute(dir_).lexically_normal().string();
  if (!dir_.empty() && dir_.back() == '/') dir_.pop_back();
}

std::string SlurmGeneration::shardLibrary(int shard) const {
  return dir_ + "/shards/shard-" + padded(shard, shardWidth(options_.array)) + ".ebba";
}
std::string SlurmGeneration::progressPath(int shard) const {
  return dir_ + "/progress/shard-" + padded(shard, shardWidth(options_.array)) + ".json";
}
std::string SlurmGeneration::logPath(int shard) const {
  return dir_ + "/logs/shard-" + padded(shard, shardWidth(options_.array)) + ".log";
}

std::string SlurmGeneration::script() const {
  std::ostringstream s;
  const int n = options_.array;
  const int w = shardWidth(n);
  std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  s << "#!/bin/bash\n";
  s << "#SBATCH --job-name=ebba-kb-" << gen_.label << "\n";
  s << "#SBATCH --array=0-" << n - 1 << "\n";
  s << "#SBATCH --ntasks=1\n";
  s << "#SBATCH --cpus-per-task=" << options_.cpus_per_task << "\n";
  if (!options_.time_limit.empty()) s << "#SBATCH --time=" << options_.time_limit << "\n";
  if (!options_.partition.empty()) s << "#SBATCH --partition=" << options_.partition << "\n";
  for (const auto& a : options_.sbatch_args) s << "#SBATCH " << a << "\n";
  // "%<w>a": the task id zero-padded like the other files of the shard.
  s << "#SBATCH --output=" << dir_ << "/logs/shard-%" << w << "a.log\n";
  s << "#SBATCH --open-mode=append\n";
  s << "#\n";
  s << "# Written by `ebba kb generate --slurm` on " << date << ": " << units_.size()
    << " behavior x scene pairs\n# in " << n << " shards, one per array task (each about "
    << (units_.size() + n - 1) / n << " pairs).\n";
  s << "# Task I runs `ebba kb generate --shard I/" << n
    << "` into its own library in shards/; a task\n"
       "# that stops (time limit, node failure, SIGKILL) resumes where it stopped when it runs "
       "again. By hand:\n"
       "#   sbatch --array=I "
    << scriptPath() << "\n";
  s << "# When every shard is complete, the same `ebba kb generate --slurm` command merges them\n"
       "# (it also follows a running job), as does\n#   ebba kb merge --into LIBRARY "
    << dir_ << "/shards/*.ebba\n";
  s << "set -eu\n";
  s << "i=${SLURM_ARRAY_TASK_ID:?run this script with sbatch (a job array)}\n";
  s << "shard=$(printf '%0" << w << "d' \"$i\")\n";
  s << "shared=" << shellQuote(dir_ + "/shards/") << "\"shard-$shard.ebba\"\n";
  s << "progress=" << shellQuote(dir_ + "/progress/") << "\"shard-$shard.json\"\n";
  std::string cmd;
  for (const auto& a : options_.task_command) cmd += " " + shellQuote(a);
  cmd += " \\\n  --shard \"$i/" + std::to_string(n) +
         "\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\" --progress-every 60 --progress-file "
         "\"$progress\" \\\n  --library";
  if (options_.scratch.empty()) {
    s << "exec" << cmd << " \"$shared\"\n";
    return s.str();
  }
  // Node-local scratch: SQLite wants a local file system (its WAL needs shared memory, and
  // network file systems lock poorly). The shard's library so far comes to the node, the run
  // works there, and the library goes back in one rename when it ends, also when Slurm's time
  // limit or scancel sends SIGTERM (ebba stops within a pair; KillWait leaves time to copy).
  s << "# Node-local scratch (--scratch): the shard's library is copied to the node, worked on\n"
       "# there and copied back when the run ends (also on the time limit's SIGTERM). A task\n"
       "# killed hard (SIGKILL, node failure) loses this attempt's pairs, not earlier ones.\n";
  s << "work=\"" << options_.scratch << "/ebba-kb-${SLURM_JOB_ID:-$$}-$shard\"\n";
  s << "mkdir -p \"$work\"\n";
  s << "local=\"$work/shard-$shard.ebba\"\n";
  s << "for f in \"\" -wal .generate-done; do\n"
       "  if [ -e \"$shared$f\" ]; then cp -p \"$shared$f\" \"$local$f\"; fi\n"
       "done\n";
  s << "copy_back() {\n"
       "  for f in \"\" -wal .generate-done; do\n"
       "    if [ -e \"$local$f\" ]; then\n"
       "      cp -p \"$local$f\" \"$shared$f.tmp\" && mv -f \"$shared$f.tmp\" \"$shared$f\"\n"
       "    else\n"
       "      rm -f \"$shared$f\"\n"
       "    fi\n"
       "  done\n"
       "}\n";
  s << "set +e\n";
  s << "child=\n";
  s << "signalled=0\n";
  s << "trap 'signalled=1; if [ -n \"$child\" ]; then kill -TERM \"$child\" 2>/dev/null; fi' TERM "
       "INT\n";
  s << cmd.substr(1) << " \"$local\" &\n";
  s << "child=$!\n";
  s << "# A signal before the run started: stop it at once.\n";
  s << "if [ \"$signalled\" = 1 ]; then kill -TERM \"$child\" 2>/dev/null; fi\n";
  s << "wait \"$child\"\n";
  s << "rc=$?\n";
  s << "# A trapped signal ends a wait early (status 128 + signal): wait again for the run's own\n"
       "# status (127: it was already collected).\n";
  s << "while [ \"$signalled\" = 1 ]; do\n"
       "  signalled=0\n"
       "  wait \"$child\"\n"
       "  r=$?\n"
       "  if [ \"$r\" -ne 127 ]; then rc=$r; fi\n"
       "done\n";
  s << "copy_back || rc=1\n";
  s << "rm -rf \"$work\"\n";
  s << "exit $rc\n";
  return s.str();
}

size_t SlurmGeneration::shardPairsDone(int shard) const {
  const std::set<std::string> done =
      generatedKeys(shardLibrary(shard), robot_, gen_.setup, gen_.operator_name, gen_.label);
  size_t n = 0;
  for (const auto& u : units_) {
    if (shardOf(u.behavior, u.scene, options_.array) == shard && done.count(u.key)) ++n;
  }
  return n;
}

SlurmSummary SlurmGeneration::run() {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  SlurmSummary sum;
  sum.pairs_total = units_.size();
  const int n = options_.array;
  for (const char* sub : {"", "/shards", "/progress", "/logs"}) {
    std::error_code ec;
    fs::create_directories(dir_ + sub, ec);
    if (ec) throw InputError(dir_ + sub, 0, "cannot create the directory: " + ec.message());
  }
  {
    const std::string text = script();
    const std::string tmp = scriptPath() + ".tmp";
    {
      std::ofstream out(tmp, std::ios::trunc);
      out << text;
      if (!out) throw InputError(tmp, 0, std::string("cannot write: ") + std::strerror(errno));
    }
    ::chmod(tmp.c_str(), 0755);
    if (::rename(tmp.c_str(), scriptPath().c_str()) != 0) {
      throw InputError(scriptPath(), 0, std::string("cannot write: ") + std::strerror(errno));
    }
    if (options_.dry_run) {
      std::cout << text;
      std::cout.flush();
      std::fprintf(stderr,
                   "kb generate: wrote %s (%zu pairs in %d shards); not submitted (--dry-run).\n"
                   "  submit: sbatch %s\n",
                   scriptPath().c_str(), units_.size(), n, scriptPath().c_str());
      sum.wall_s = elapsed();
      return sum;
    }
  }
  for (const char* tool : {"sbatch", "squeue", "scontrol"}) {
    if (findExecutable(tool).empty()) {
      throw InputError(std::string("kb generate: --slurm needs '") + tool +
                       "' on PATH (Debian's slurm-client), or use --dry-run to only write the "
                       "script");
    }
  }
  DriverState st = loadState(statePath(), n);
  g_stop = 0;
  struct sigaction sa {
  }, old_int{}, old_term{};
  sa.sa_handler = onDriverStop;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);

  std::vector<bool> complete(n, false);
  auto shardComplete = [&](int i) {
    const nlohmann::json p = readProgress(progressPath(i));
    // Complete for this grid and these shards: a progress file of another grid (scenes added
    // to the scenarios file, say) or another --array does not count.
    if (p.value("state", "") == "complete" && p.value("shards", -1) == n &&
        p.value("pairs_total", size_t{0}) == shard_pairs_[i]) {
      return true;
    }
    // A shard done before this driver existed (or whose progress file is lost) counts by its
    // library, the only truth.
    return shardPairsDone(i) == shard_pairs_[i];
  };
  for (int i = 0; i < n; ++i) complete[i] = st.shard_job[i].empty() && shardComplete(i);

  auto submit = [&](const std::vector<int>& shards) {
    if (shards.empty()) return;
    std::vector<std::string> cmd = {"sbatch", "--parsable", "--array=" + joinText(shards, ","),
                                    scriptPath()};
    ProcessResult r;
    for (int attempt = 0;; ++attempt) {
      r = runProcess(cmd, 120);
      if (r.ok() || attempt >= 4 || g_stop) break;
      // The controller busy or restarting: Slurm's own advice is to try again. A refusal
      // (a partition that does not exist, a time above its limit) is final.
      const std::string why = r.err + r.out;
      bool transient = r.timed_out;
      for (const char* t : {"timed out", "Unable to contact", "temporarily", "try again",
                            "Connection refused", "Zero Bytes were transmitted"}) {
        if (why.find(t) != std::string::npos) transient = true;
      }
      if (!transient) break;
      std::fprintf(stderr, "kb generate: sbatch failed (%s); trying again in 10 s\n",
                   firstLine(r.err + r.out).c_str());
      for (int k = 0; k < 100 && !g_stop; ++k) ::usleep(100000);
    }
    if (!r.ok()) {
      throw InputError("kb generate: sbatch failed (exit " + std::to_string(r.exit_code) +
                       "): " + firstLine(r.err + r.out));
    }
    // --parsable prints "jobid" or "jobid;cluster".
    const std::string id = firstLine(r.out).substr(0, firstLine(r.out).find(';'));
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
      throw InputError("kb generate: sbatch printed no job id: '" + firstLine(r.out) + "'");
    }
    st.jobs.push_back(id);
    for (int i : shards) {
      ++st.attempts[i];
      st.shard_job[i] = id + "_" + std::to_string(i);
    }
    saveState(statePath(), st);
    std::fprintf(stderr, "kb generate: submitted job %s: array tasks %s of %s\n", id.c_str(),
                 joinText(shards, ",").c_str(), scriptPath().c_str());
  };

  // A rerun: the tasks of earlier runs still queued are followed; the others, however they
  // ended (a cancel included: running the command again asks to go on), are submitted again.
  if (const std::string ids = jobIds(st.shard_job); !ids.empty()) {
    std::map<std::string, std::string> queued;
    if (std::string error; !queuedTasks(ids, &queued, &error)) {
      throw InputError("kb generate: squeue failed (" + error + ")");
    }
    for (int i = 0; i < n; ++i) {
      if (st.shard_job[i].empty() || queued.count(st.shard_job[i])) continue;
      st.shard_job[i].clear();
      st.attempts[i] = 0;
      complete[i] = shardComplete(i);
    }
    saveState(statePath(), st);
  }
  // Submit every shard that is not complete and not queued.
  {
    std::vector<int> todo;
    for (int i = 0; i < n; ++i) {
      if (!complete[i] && st.shard_job[i].empty()) todo.push_back(i);
    }
    const int done = static_cast<int>(std::count(complete.begin(), complete.end(), true));
    std::fprintf(stderr,
                 "kb generate: %zu pairs in %d shards in %s; %d shards complete before, %zu to "
                 "submit, %d still queued from before\n",
                 units_.size(), n, dir_.c_str(), done, todo.size(),
                 n - done - static_cast<int>(todo.size()));
    submit(todo);
  }

  size_t pairs_at_start = 0;
  bool first_poll = true;
  auto lastPrint = Clock::now() - std::chrono::hours(1);
  int squeue_failures = 0;
  while (!g_stop) {
    // The tasks still in the queue, by shard, with their state.
    std::map<std::string, std::string> queued;  // "job_task" -> state
    if (std::string error; !queuedTasks(jobIds(st.shard_job), &queued, &error)) {
      // The controller may be restarting; the tasks are not lost, so ask again later.
      if (++squeue_failures == 1 || squeue_failures % 30 == 0) {
        std::fprintf(stderr, "kb generate: squeue failed (%s); asking again\n", error.c_str());
      }
      for (int k = 0; k < options_.poll_s * 10 && !g_stop; ++k) ::usleep(100000);
      continue;
    }
    squeue_failures = 0;
    // Tasks that left the queue: complete, or ended early (resubmitted within the limit).
    std::vector<int> resubmit;
    for (int i = 0; i < n; ++i) {
      if (st.shard_job[i].empty() || queued.count(st.shard_job[i])) continue;
      const std::string task = st.shard_job[i];
      st.shard_job[i].clear();
      if (shardComplete(i)) {
        complete[i] = true;
        continue;
      }
      const std::string how = endState(task);
      const size_t done = shardPairsDone(i);
      if (how.rfind("CANCELLED", 0) == 0) {
        std::fprintf(stderr,
                     "kb generate: task %s (shard %d) was cancelled with %zu of %zu pairs done; "
                     "not resubmitted (run the same command again to resubmit it)\n",
                     task.c_str(), i, done, shard_pairs_[i]);
        st.given_up[i] = true;
      } else if (st.attempts[i] > options_.max_resubmits) {
        std::fprintf(stderr,
                     "kb generate: task %s (shard %d) ended %s with %zu of %zu pairs done after "
                     "%d attempts; giving up on it (see %s)\n",
                     task.c_str(), i, how.empty() ? "early" : how.c_str(), done, shard_pairs_[i],
                     st.attempts[i], logPath(i).c_str());
        st.given_up[i] = true;
      } else {
        std::fprintf(stderr,
                     "kb generate: task %s (shard %d) ended %s with %zu of %zu pairs done; "
                     "resubmitting it to resume (attempt %d of %d)\n",
                     task.c_str(), i, how.empty() ? "early" : how.c_str(), done, shard_pairs_[i],
                     st.attempts[i] + 1, options_.max_resubmits + 1);
        resubmit.push_back(i);
      }
    }
    saveState(statePath(), st);
    submit(resubmit);

    // Progress: pairs from the shards' own progress files (complete shards by their count).
    size_t pairs = 0;
    int running = 0, pending = 0;
    for (const auto& [task, state] : queued) {
      if (state == "RUNNING" || state == "COMPLETING") ++running;
      if (state == "PENDING" || state == "CONFIGURING") ++pending;
    }
    for (int i = 0; i < n; ++i) {
      const nlohmann::json p = readProgress(progressPath(i));
      pairs += complete[i] ? shard_pairs_[i] : p.value("pairs_done", size_t{0});
    }
    if (first_poll) pairs_at_start = pairs;
    first_poll = false;
    sum.pairs_done = pairs;
    const int n_complete = static_cast<int>(std::count(complete.begin(), complete.end(), true));
    const int n_given_up =
        static_cast<int>(std::count(st.given_up.begin(), st.given_up.end(), true));
    const bool all_ended = n_complete + n_given_up == n;
    if (all_ended || std::chrono::duration<double>(Clock::now() - lastPrint).count() >= 10.0) {
      lastPrint = Clock::now();
      const double e = elapsed();
      std::string eta = "-";
      if (pairs > pairs_at_start) {
        eta = formatClock(e / static_cast<double>(pairs - pairs_at_start) *
                          static_cast<double>(units_.size() - pairs));
      }
      std::fprintf(stderr,
                   "kb generate: %zu/%zu pairs; shards: %d complete, %d running, %d pending; %s "
                   "elapsed, %s left\n",
                   pairs, units_.size(), n_complete, running, pending, formatClock(e).c_str(),
                   all_ended ? "0:00" : eta.c_str());
    }
    if (all_ended) break;
    for (int k = 0; k < options_.poll_s * 10 && !g_stop; ++k) ::usleep(100000);
  }
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  sum.jobs = st.jobs;
  for (int i = 0; i < n; ++i) {
    if (st.given_up[i]) sum.gave_up.push_back(i);
  }
  if (g_stop) {
    sum.interrupted = true;
    const std::string queued_jobs = jobIds(st.shard_job);
    std::fprintf(stderr,
                 "kb generate: stopped following; %s. Run the same command again to follow and "
                 "merge%s.\n",
                 queued_jobs.empty() ? "no task is queued"
                                     : ("job " + queued_jobs + " keeps running").c_str(),
                 queued_jobs.empty() ? "" : (", or cancel with: scancel " + queued_jobs).c_str());
    sum.wall_s = elapsed();
    return sum;
  }
  if (!sum.gave_up.empty()) {
    // Forget the given-up state so that a rerun resubmits them with fresh attempts.
    for (int i : sum.gave_up) st.attempts[i] = 0;
    saveState(statePath(), st);
    sum.wall_s = elapsed();
    return sum;
  }
  // Every shard complete: check each by its library (not only its progress file), then merge
  // all of them in one transaction, and the pairs without experience into the sidecar.
  const auto m0 = Clock::now();
  std::vector<std::string> libraries;
  std::set<std::string> empty_pairs;
  for (int i = 0; i < n; ++i) {
    const size_t done = shardPairsDone(i);
    if (done != shard_pairs_[i]) {
      throw InputError(shardLibrary(i), 0,
                       "shard " + std::to_string(i) + " says it is complete but holds " +
                           std::to_string(done) + " of its " + std::to_string(shard_pairs_[i]) +
                           " pairs; delete " + progressPath(i) + " and run again");
    }
    if (fs::exists(shardLibrary(i))) libraries.push_back(shardLibrary(i));
    std::ifstream side(shardLibrary(i) + ".generate-done");
    for (std::string line; std::getline(side, line);) {
      if (!line.empty()) empty_pairs.insert(line);
    }
  }
  std::fprintf(stderr, "kb generate: all %d shards complete; merging them into %s\n", n,
               gen_.library.c_str());
  auto target = ExperienceRecorder::openOrCreate(gen_.library, robot_);
  const auto counts = target.mergeFrom(libraries);
  sum.experiences_added = counts.total_added;
  sum.experiences_skipped = counts.total_skipped;
  {
    std::set<std::string> have;
    {
      std::ifstream side(gen_.library + ".generate-done");
      for (std::string line; std::getline(side, line);) have.insert(line);
    }
    std::string add;
    for (const auto& k : empty_pairs) {
      if (!have.count(k)) add += k + "\n";
    }
    if (!add.empty()) {
      const std::string path = gen_.library + ".generate-done";
      const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
      if (fd < 0) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
      const bool ok = writeAll(fd, add.data(), add.size()) && ::fsync(fd) == 0;
      ::close(fd);
      if (!ok) throw InputError(path, 0, std::string("cannot write: ") + std::strerror(errno));
    }
  }
  sum.merge_s = std::chrono::duration<double>(Clock::now() - m0).count();
  for (int i = 0; i < n; ++i) {
    const nlohmann::json p = readProgress(progressPath(i));
    sum.cpu_s += p.value("cpu_s_total", p.value("cpu_s", 0.0));
  }
  {
    const auto all = adaptation::BehaviorLibrary::open(gen_.library, robot_);
    adaptation::ExperienceFilter f;
    f.setup = gen_.setup;
    f.operator_name = gen_.operator_name;
    f.label = gen_.label;
    sum.experiences_total = all.experienceCount(f);
  }
  sum.merged = true;
  sum.pairs_done = units_.size();
  sum.wall_s = elapsed();
  return sum;
}

}  // namespace ebba::app
