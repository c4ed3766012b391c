#include "app/generation/knowledge_generation.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/generation/slurm_generation.h"
#include "app/station/experience_recorder.h"
#include "app/station/station.h"
#include "core/fd_io.h"
#include "core/input_error.h"
#include "core/number_text.h"

namespace ebba::app {
namespace {

// Every setting of the physics that changes a walk, as text (full precision).
std::string physicsKey(const sim::PhysicsParams& p) {
  std::ostringstream k;
  k.precision(17);
  k << p.step_s << "," << p.iterations << ","
    << (p.stepper == sim::Stepper::Exact ? "exact" : "quickstep") << "," << p.sor_w << ","
    << p.joint.stiffness << "," << p.joint.damping << "," << p.servo_damping << ","
    << (p.warm_start ? "warm" : "cold") << "," << p.gravity.x() << "," << p.gravity.y() << ","
    << p.gravity.z() << "," << p.max_contacts << "," << p.max_linear_speed << ","
    << p.max_angular_speed;
  // Added after the keys above were in use: the default order adds nothing, so that the pairs
  // of libraries generated before keep their keys.
  if (p.sweep_order == sim::SweepOrder::Trunk) k << ",trunk";
  return k.str();
}

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onStopSignal(int) {
  g_stop = 1;
}

// Worker -> parent: which unit, and how many experiences it stored (-1: failed).
struct Report {
  std::int64_t unit;
  std::int64_t experiences;
};
constexpr std::int64_t kQuit = -1;

struct Worker {
  pid_t pid = -1;
  int to_worker = -1, from_worker = -1;
  bool busy = false;
  std::int64_t unit = -1;  // the pair it is evaluating while busy
  bool died = false;       // ended without reporting its pair
};

// The worker's loop: units from `in`, a report per unit to `out`; never returns.
[[noreturn]] void workerMain(const KnowledgeGeneration& gen, int in, int out) {
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // the parent died (SIGKILL): stop too
  int code = 0;
  try {
    std::int64_t unit = 0;
    while (!g_stop && readAll(in, &unit, sizeof unit) && unit != kQuit) {
      Report r{unit, -1};
      try {
        const WorkUnit& u = gen.units().at(static_cast<size_t>(unit));
        const PairResult res = gen.evaluate(u, &g_stop);
        if (res.aborted) break;  // dropped unstored
        // A fresh connection per pair: a connection kept across commits can hold a stale read
        // snapshot, and its next write then fails at once ("database is locked") instead of
        // waiting for the other workers. Transient lock errors are retried.
        for (int attempt = 0;; ++attempt) {
          try {
            adaptation::BehaviorLibrary library =
                adaptation::BehaviorLibrary::open(gen.options().library);
            gen.commit(library, u, res);
            break;
          } catch (const std::exception& e) {
            if (attempt >= 4 || std::string(e.what()).find("locked") == std::string::npos) throw;
            ::usleep(200000);
          }
        }
        r.experiences = static_cast<std::int64_t>(res.experiences.size());
      } catch (const std::exception& e) {
        std::cerr << "kb generate: worker " << ::getpid() << ": pair " << unit << ": " << e.what()
                  << "\n";
      }
      if (!writeAll(out, &r, sizeof r)) break;
    }
  } catch (const std::exception& e) {
    std::cerr << "kb generate: worker " << ::getpid() << ": " << e.what() << "\n";
    code = 2;
  }
  std::cerr.flush();
  ::_exit(code);
}

// The generate lock: one run per library at a time (the thesis' experiment file that blocks a
// behavior for other instances, 4.4.2, generalized to the whole queue).
int takeLock(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(path, 0, std::string("cannot open the lock: ") + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw InputError(path, 0, "another `ebba kb generate` is running on this library");
  }
  return fd;
}

// CPU seconds (user + system) of a live process from /proc/PID/stat; 0 if it is gone.
double processCpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  double ticks = 0.0;
  // After the name: state is field 3; utime and stime are fields 14 and 15.
  for (int k = 3; k <= 15 && fields >> f; ++k) {
    if (k >= 14) ticks += std::strtod(f.c_str(), nullptr);
  }
  return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// Replaces `path` by `text` atomically (a reader sees the old or the new file, never half).
void replaceFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out) throw InputError(tmp, 0, std::string("cannot write: ") + std::strerror(errno));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    throw InputError(path, 0, std::string("cannot replace: ") + std::strerror(errno));
  }
}

}  // namespace

int shardOf(size_t behavior, size_t scene, int count) {
  return static_cast<int>((behavior + scene) % static_cast<size_t>(count < 1 ? 1 : count));
}

KnowledgeGeneration::KnowledgeGeneration(const GenerationOptions& options)
    : options_(options),
      base_(loadScenario(options.robot, "flat")),
      schema_(control::BehaviorSchema::fromRobot(*base_.robot)),
      generator_(BehaviorGenerator::load(options.grid_file, schema_)),
      scenes_(ScenarioGenerator::load(options.scenarios_file)) {
  if (options_.jobs < 1 || options_.jobs > 256) {
    throw InputError("kb generate: --jobs must be between 1 and 256");
  }
  if (options_.library.empty()) throw InputError("kb generate: no --library");
  if (options_.shard_count < 1 || options_.shard_index < 0 ||
      options_.shard_index >= options_.shard_count) {
    throw InputError("kb generate: --shard " + std::to_string(options_.shard_index) + "/" +
                     std::to_string(options_.shard_count) +
                     ": expected I/N with N >= 1 and 0 <= I < N");
  }
  if (!options_.physics) options_.physics = sim::robotPhysics(*base_.robot);
  behaviors_ = generator_.behaviors(options_.seed);
  const auto& g = generator_.grid();
  // The controller options take part only where they are not the controller walked before
  // they existed (keylessController()), so that the keys of libraries generated then stay valid.
  const nlohmann::json ctrl = controllerKey(options_.control);
  const std::string ctrlKey = ctrl.is_null() ? "" : "controller " + ctrl.dump() + "|";
  // The physics likewise: a pair walked with another step, other sweeps, another velocity loop
  // or the warm start is another pair (kept beside the first, never taken for it).
  // Keys compare with the rigid setting, not with the robot's physics: a library generated
  // before a robot's robot.yaml set its physics keeps its keys, which then no longer match.
  const std::string physKey = physicsKey(*options_.physics) == physicsKey(sim::PhysicsParams{})
                                  ? ""
                                  : "physics " + physicsKey(*options_.physics) + "|";
  for (size_t b = 0; b < behaviors_.size(); ++b) {
    std::ostringstream content;
    content.precision(17);
    content << base_.robot->name << "|" << options_.setup << "|" << g.evaluation_s << "|"
            << g.warmup_cycles << "|" << options_.seed << "|" << ctrlKey << physKey;
    for (double v : behaviors_[b].values) content << v << ",";
    for (size_t s = 0; s < scenes_.count(); ++s) {
      if (shardOf(b, s, options_.shard_count) != options_.shard_index) continue;
      const std::string hash = hashHex(content.str() + "|" + scenes_.scenes()[s].track_yaml);
      units_.push_back(
          {b, s, "gen:" + options_.label + ":" + hash + ":" + scenes_.scenes()[s].name});
    }
  }
}

std::set<std::string> KnowledgeGeneration::doneKeys() const {
  return generatedKeys(options_.library, base_.robot->name, options_.setup, options_.operator_name,
                       options_.label);
}

PairResult KnowledgeGeneration::evaluate(const WorkUnit& unit,
                                         const volatile std::sig_atomic_t* stop) const {
  Scenario sc = base_;
  sc.track = scenes_.track(unit.scene);
  StationOptions opt;
  opt.sim.seed = options_.seed;
  opt.sim.physics = options_.physics;
  opt.evaluation = options_.evaluation;
  opt.control = options_.control;
  Station st(sc, opt);
  PairResult res;
  int skip = generator_.grid().warmup_cycles;
  st.addExperienceListener([&](Station&, const adaptation::Experience& in) {
    if (skip > 0) {
      --skip;
      return;
    }
    adaptation::Experience e = in;
    e.setup = options_.setup;
    e.action = "walk";
    e.motion_controller = "cpg";
    e.selection = adaptation::Selection::Auto;
    e.label = options_.label;
    e.operator_name = options_.operator_name;
    e.session = unit.key;
    res.experiences.push_back(e);
  });
  st.controller().setBehaviorImmediately(behaviors_.at(unit.behavior));
  st.controller().setWalking(true);
  // A cycle that ends at evaluation_s (within a few physics steps) still counts.
  const double until = generator_.grid().evaluation_s + 0.02;
  while (st.time() < until) {
    if (stop && *stop) {
      res.aborted = true;
      break;
    }
    if (!st.step()) {
      res.diverged = true;
      break;
    }
    if (st.status().tipped) {
      res.tipped = true;  // the cycles before the fall stay valid experiences
      break;
    }
    const auto& p = st.status().base.position;
    if (!sc.track->bounds.contains(p.x(), p.y())) {
      res.left_scene = true;
      break;
    }
  }
  res.sim_s = st.time();
  return res;
}

void KnowledgeGeneration::commit(adaptation::BehaviorLibrary& library, const WorkUnit& unit,
                                 const PairResult& result) const {
  if (!result.experiences.empty()) {
    // One transaction per pair: after a crash the pair is either complete or absent.
    library.storeAll(result.experiences);
    return;
  }
  // No experience: the library cannot hold the pair, the sidecar does.
  const std::string path = sidecarPath();
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  const std::string line = unit.key + "\n";
  const bool ok = writeAll(fd, line.data(), line.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!ok) throw InputError(path, 0, std::string("cannot write: ") + std::strerror(errno));
}

GenerationSummary KnowledgeGeneration::run() {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  GenerationSummary sum;
  sum.pairs_total = units_.size();
  // Create the library (and close it again: no connection may cross a fork).
  { ExperienceRecorder::openOrCreate(options_.library, base_.robot->name); }
  const int lock = takeLock(lockPath());
  const std::set<std::string> done = doneKeys();
  std::vector<std::int64_t> pending;
  for (size_t i = 0; i < units_.size(); ++i) {
    if (done.count(units_[i].key)) {
      ++sum.pairs_skipped;
    } else {
      pending.push_back(static_cast<std::int64_t>(i));
    }
  }
  if (options_.max_pairs > 0 && static_cast<long long>(pending.size()) > options_.max_pairs) {
    pending.resize(static_cast<size_t>(options_.max_pairs));
  }
  const size_t todo = pending.size();
  if (options_.progress) {
    std::fprintf(stderr,
                 "kb generate: %zu behaviors x %zu scenes = %zu pairs%s, %zu done before, %zu to "
                 "evaluate with %d worker%s\n",
                 behaviors_.size(), scenes_.count(),
                 options_.shard_count > 1 ? behaviors_.size() * scenes_.count() : units_.size(),
                 options_.shard_count > 1 ? (", shard " + std::to_string(options_.shard_index) +
                                             "/" + std::to_string(options_.shard_count) + " has " +
                                             std::to_string(units_.size()))
                                                .c_str()
                                          : "",
                 sum.pairs_skipped, todo, options_.jobs, options_.jobs == 1 ? "" : "s");
  }
  g_stop = 0;
  struct sigaction sa {
  }, old_int{}, old_term{};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);
  std::signal(SIGPIPE, SIG_IGN);

  std::vector<Worker> workers;
  size_t next = 0;
  const int jobs = static_cast<int>(std::min<size_t>(options_.jobs, std::max<size_t>(todo, 1)));
  std::cerr.flush();
  std::fflush(nullptr);
  for (int k = 0; k < jobs && todo > 0; ++k) {
    int down[2], up[2];
    if (::pipe2(down, O_CLOEXEC) != 0 || ::pipe2(up, O_CLOEXEC) != 0) {
      throw InputError(std::string("kb generate: pipe: ") + std::strerror(errno));
    }
    const pid_t pid = ::fork();
    if (pid < 0) throw InputError(std::string("kb generate: fork: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(down[1]);
      ::close(up[0]);
      for (const auto& w : workers) {
        ::close(w.to_worker);
        ::close(w.from_worker);
      }
      workerMain(*this, down[0], up[1]);
    }
    ::close(down[0]);
    ::close(up[1]);
    workers.push_back({pid, down[1], up[0], false});
  }
  auto feed = [&](Worker& w) {
    const std::int64_t u = next < todo ? pending[next++] : kQuit;
    w.busy = u != kQuit && writeAll(w.to_worker, &u, sizeof u);
    w.unit = w.busy ? u : -1;
    if (u == kQuit) writeAll(w.to_worker, &u, sizeof u);
    // A worker that cannot take its pair (it is gone): the pair goes back to the queue end.
    if (u != kQuit && !w.busy) {
      --next;
      w.died = true;
    }
  };
  for (auto& w : workers) feed(w);

  auto lastPrint = Clock::now();
  size_t finished = 0;  // reports received
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  // The progress line on stderr and, with progress_file, the same figures as JSON; `state` is
  // running, complete (every pair of the shard done), incomplete (failed or left pairs) or
  // interrupted.
  // CPU time of the shard's earlier attempts (a resumed run): carried on from its progress file.
  double cpu_before = 0.0;
  if (!options_.progress_file.empty()) {
    std::ifstream in(options_.progress_file);
    try {
      nlohmann::json old;
      if (in >> old; old.is_object()) {
        cpu_before = old.value("cpu_s_total", old.value("cpu_s", 0.0));
      }
    } catch (const nlohmann::json::exception&) {
      // No earlier figure (a first run, or a file cut short): count from zero.
    }
  }
  auto progress = [&](const char* state, bool print = true) {
    const double e = elapsed();
    const bool running = std::strcmp(state, "running") == 0;
    if (!options_.progress_file.empty()) {
      char host[256] = "";
      ::gethostname(host, sizeof host - 1);
      nlohmann::json j;
      j["shard"] = options_.shard_index;
      j["shards"] = options_.shard_count;
      j["pairs_total"] = units_.size();
      j["pairs_done"] = sum.pairs_skipped + sum.pairs_done;
      j["pairs_failed"] = sum.pairs_failed;
      j["experiences"] = sum.experiences;
      j["elapsed_s"] = e;
      // This process and its workers that have ended (all of them once the run is over).
      rusage self{}, kids{};
      ::getrusage(RUSAGE_SELF, &self);
      ::getrusage(RUSAGE_CHILDREN, &kids);
      auto secs = [](const timeval& t) { return t.tv_sec + t.tv_usec * 1e-6; };
      double cpu =
          secs(self.ru_utime) + secs(self.ru_stime) + secs(kids.ru_utime) + secs(kids.ru_stime);
      // Workers still running are not in RUSAGE_CHILDREN yet: their own counters.
      if (running) {
        for (const auto& w : workers) cpu += processCpuSeconds(w.pid);
      }
      j["cpu_s"] = cpu;                     // this attempt
      j["cpu_s_total"] = cpu_before + cpu;  // every attempt of this shard
      j["state"] = state;
      j["host"] = host;
      j["pid"] = static_cast<long>(::getpid());
      try {
        replaceFile(options_.progress_file, j.dump() + "\n");
      } catch (const InputError& err) {
        // Progress is a courtesy; the pairs are in the library whatever happens to this file.
        std::fprintf(stderr, "kb generate: %s\n", err.what());
      }
    }
    if (!options_.progress || !print) return;
    std::string eta = "-";
    if (finished > 0) eta = formatClock(e / finished * static_cast<double>(todo - finished));
    std::fprintf(stderr,
                 "kb generate: %zu/%zu pairs (%zu done before, this run %zu/%zu), %lld "
                 "experiences, %s elapsed, %s left%s\n",
                 sum.pairs_skipped + finished, units_.size(), sum.pairs_skipped, finished, todo,
                 sum.experiences, formatClock(e).c_str(), running ? eta.c_str() : "0:00",
                 sum.interrupted ? " (interrupted)" : "");
  };
  progress("running", false);
  while (true) {
    std::vector<pollfd> fds;
    std::vector<Worker*> owners;
    for (auto& w : workers) {
      if (w.busy) {
        fds.push_back({w.from_worker, POLLIN, 0});
        owners.push_back(&w);
      }
    }
    if (fds.empty()) break;
    if (g_stop) {
      sum.interrupted = true;
      for (auto& w : workers) ::kill(w.pid, SIGTERM);
      break;
    }
    const int n = ::poll(fds.data(), fds.size(), 200);
    if (n < 0 && errno != EINTR) break;
    for (size_t i = 0; n > 0 && i < fds.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = *owners[i];
      Report r{};
      if (!readAll(w.from_worker, &r, sizeof r)) {
        // The worker ended without its report (killed, crashed): its pair stays undone and is
        // a failed pair of this run, unless the run is being stopped anyway.
        w.busy = false;
        if (!g_stop) {
          w.died = true;
          ++sum.pairs_failed;
          ++finished;
          std::fprintf(stderr, "kb generate: worker %d ended while evaluating pair %lld\n",
                       static_cast<int>(w.pid), static_cast<long long>(w.unit));
          // Its pair is undone; the others go on. With every worker gone, the rest of the
          // queue is failed below.
        }
        continue;
      }
      ++finished;
      if (r.experiences < 0) {
        ++sum.pairs_failed;
      } else {
        ++sum.pairs_done;
        sum.experiences += r.experiences;
        if (r.experiences == 0) ++sum.pairs_empty;
      }
      feed(w);
    }
    if (std::chrono::duration<double>(Clock::now() - lastPrint).count() >=
        options_.progress_period_s) {
      lastPrint = Clock::now();
      progress("running");
    }
  }
  for (auto& w : workers) {
    ::close(w.to_worker);
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    // A report written just before the stop still counts (the pair is committed).
    Report r{};
    while (readAll(w.from_worker, &r, sizeof r)) {
      ++finished;
      if (r.experiences >= 0) {
        ++sum.pairs_done;
        sum.experiences += r.experiences;
        if (r.experiences == 0) ++sum.pairs_empty;
      } else {
        ++sum.pairs_failed;
      }
    }
    ::close(w.from_worker);
  }
  if (g_stop) sum.interrupted = true;
  if (!sum.interrupted) {
    // Pairs of this run that never got a report (every worker died before them) are failed
    // too: a run that did not do its queue must not look complete.
    const size_t accounted = sum.pairs_done + sum.pairs_failed;
    if (accounted < todo) {
      std::fprintf(stderr, "kb generate: %zu pairs were not evaluated (no worker left)\n",
                   todo - accounted);
      sum.pairs_failed += todo - accounted;
    }
  }
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  ::close(lock);
  sum.wall_s = elapsed();
  const bool complete = !sum.interrupted && sum.pairs_failed == 0 &&
                        sum.pairs_skipped + sum.pairs_done == units_.size();
  progress(sum.interrupted ? "interrupted" : complete ? "complete" : "incomplete");
  return sum;
}

}  // namespace ebba::app
