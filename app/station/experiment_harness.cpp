#include "app/station/experiment_harness.h"

#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "core/fd_io.h"
#include "core/input_error.h"
#include "core/number_text.h"

namespace ebba::app {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onHarnessStop(int) {
  g_stop = 1;
}

struct Worker {
  pid_t pid = -1;
  int fd = -1;
  const ExperimentJob* job = nullptr;
  std::string out;
};

bool validKey(const std::string& k) {
  if (k.empty() || k.size() > 200 || k[0] == '.') return false;
  for (char c : k) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.' || c == '=';
    if (!ok) return false;
  }
  return true;
}

// Restores the previous SIGINT/SIGTERM handlers when it goes out of scope.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = onHarnessStop;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

int waitFor(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace

ExperimentHarness::ExperimentHarness(const HarnessOptions& options) : options_(options) {
  if (options_.jobs < 1 || options_.jobs > 256) {
    throw InputError("experiment: --jobs must be 1..256");
  }
  if (options_.out_dir.empty()) return;  // in memory: nothing stored, nothing resumed
  runs_dir_ = (fs::path(options_.out_dir) / (options_.name + ".runs")).string();
  std::error_code ec;
  fs::create_directories(runs_dir_, ec);
  if (ec || !fs::is_directory(runs_dir_)) {
    throw InputError(runs_dir_, 0,
                     "--out: cannot create the folder" + (ec ? ": " + ec.message() : ""));
  }
  for (const auto& it : fs::directory_iterator(runs_dir_)) {
    const fs::path p = it.path();
    if (p.extension() != ".json" || p.filename().string()[0] == '.') continue;
    std::ifstream in(p);
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("input") || !j.contains("result") ||
        !j["result"].is_object()) {
      throw InputError(p.string(), 0,
                       "a stored run that does not parse (want {\"input\", \"result\"}); delete "
                       "it to run that job again");
    }
    stored_[p.stem().string()] = std::move(j);
  }
}

void ExperimentHarness::store(const std::string& key, const nlohmann::json& input,
                              const nlohmann::json& result) {
  if (runs_dir_.empty()) return;
  const fs::path file = fs::path(runs_dir_) / (key + ".json");
  const fs::path tmp = fs::path(runs_dir_) / ("." + key + ".json.tmp");
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(tmp.string(), 0, std::string("cannot write: ") + strerror(errno));
    f << nlohmann::json{{"input", input}, {"result", result}}.dump() << "\n";
    f.close();
    if (!f) throw InputError(tmp.string(), 0, "the file could not be written in full");
  }
  fs::rename(tmp, file);
  stored_[key] = {{"input", input}, {"result", result}};
}

std::map<std::string, nlohmann::json> ExperimentHarness::run(const std::vector<ExperimentJob>& jobs,
                                                             const ExperimentJobRunner& runner,
                                                             const ExperimentJobSummary& summary) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::set<std::string> keys;
  std::deque<const ExperimentJob*> queue;
  std::map<std::string, nlohmann::json> results;
  for (const auto& j : jobs) {
    if (!validKey(j.key)) throw InputError("experiment: job key '" + j.key + "' is not valid");
    if (!keys.insert(j.key).second) throw InputError("experiment: job '" + j.key + "' twice");
    const auto it = stored_.find(j.key);
    if (it != stored_.end()) {
      // A stored run counts only for the same inputs: another library or option under the same
      // --out is a mistake to report, not a result to reuse.
      if (it->second["input"] != j.input) {
        throw InputError((fs::path(runs_dir_) / (j.key + ".json")).string(), 0,
                         "this run was made with other inputs (" + it->second["input"].dump() +
                             ", now " + j.input.dump() +
                             "); use another --out, or delete the folder to run it again");
      }
      results[j.key] = it->second["result"];
      ++resumed_;
    } else {
      queue.push_back(&j);
    }
  }
  const size_t total = queue.size();
  if (options_.progress && !results.empty()) {
    std::fprintf(stderr, "%s: %zu of %zu runs found in %s, %zu to run\n", options_.name.c_str(),
                 results.size(), jobs.size(), runs_dir_.c_str(), total);
  }

  StopSignals signals;
  std::vector<Worker> workers;
  size_t finished = 0;
  auto start = [&](const ExperimentJob* job) {
    int fds[2];
    if (::pipe(fds) != 0) throw InputError(std::string("experiment: pipe: ") + strerror(errno));
    std::cerr.flush();
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw InputError(std::string("experiment: fork: ") + strerror(errno));
    if (pid == 0) {
      ::close(fds[0]);
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // the parent died: stop too
      nlohmann::json r;
      try {
        r = runner(job->input);
      } catch (const std::exception& e) {
        r = {{"error", e.what()}};
      }
      if (!r.is_object()) r = {{"error", "the job returned no JSON object"}};
      const std::string text = r.dump();
      const bool ok = writeAll(fds[1], text.data(), text.size());
      ::close(fds[1]);
      std::cerr.flush();
      ::_exit(ok ? 0 : 1);
    }
    ::close(fds[1]);
    workers.push_back({pid, fds[0], job, {}});
  };
  auto finish = [&](const ExperimentJob& job, nlohmann::json r) {
    store(job.key, job.input, r);
    results[job.key] = r;
    ++ran_;
    ++finished;
    if (!options_.progress) return;
    const double el = std::chrono::duration<double>(Clock::now() - t0).count();
    const double left = el / static_cast<double>(finished) * static_cast<double>(total - finished);
    const std::string what = r.contains("error") ? "FAILED (" + r["error"].get<std::string>() + ")"
                                                 : (summary ? summary(r) : std::string("done"));
    std::fprintf(stderr, "%s: %zu/%zu %s: %s; %s elapsed, %s left\n", options_.name.c_str(),
                 finished, total, job.label.empty() ? job.key.c_str() : job.label.c_str(),
                 what.c_str(), formatClock(el).c_str(), formatClock(left).c_str());
  };

  while (true) {
    while (!g_stop && !queue.empty() && workers.size() < static_cast<size_t>(options_.jobs)) {
      start(queue.front());
      queue.pop_front();
    }
    if (workers.empty() || g_stop) break;
    std::vector<pollfd> fds;
    for (const auto& w : workers) fds.push_back({w.fd, POLLIN, 0});
    const int n = ::poll(fds.data(), fds.size(), 200);
    if (n < 0 && errno != EINTR) break;
    std::vector<Worker> running;
    for (size_t i = 0; i < workers.size(); ++i) {
      Worker& w = workers[i];
      bool eof = false;
      if (n > 0 && (fds[i].revents & (POLLIN | POLLHUP | POLLERR))) {
        char buf[4096];
        const ssize_t got = ::read(w.fd, buf, sizeof buf);
        if (got > 0) {
          w.out.append(buf, static_cast<size_t>(got));
        } else if (got == 0 || errno != EINTR) {
          eof = true;
        }
      }
      if (!eof) {
        running.push_back(std::move(w));
        continue;
      }
      ::close(w.fd);
      const int status = waitFor(w.pid);
      if (g_stop) continue;  // the interrupt ended it: neither a result nor a failure
      nlohmann::json r = nlohmann::json::parse(w.out, nullptr, false);
      if (r.is_discarded() || !r.is_object()) {
        // No whole result: the worker was killed or crashed. A failed job, not a lost one.
        r = {{"error", WIFSIGNALED(status)
                           ? "the worker was killed by signal " + std::to_string(WTERMSIG(status))
                           : "the worker ended without a result (status " +
                                 std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                                 ")"}};
      }
      finish(*w.job, std::move(r));
    }
    workers = std::move(running);
  }
  if (g_stop) {
    interrupted_ = true;
    for (auto& w : workers) ::kill(w.pid, SIGTERM);
    for (auto& w : workers) {
      waitFor(w.pid);
      ::close(w.fd);
    }
  }
  for (const auto& [k, r] : results) {
    if (r.contains("error")) ++failed_;
  }
  return results;
}

}  // namespace ebba::app
