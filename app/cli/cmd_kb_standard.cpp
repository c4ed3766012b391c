// `ebba kb standard`: a robot's standard knowledge base, built from exactly the recipe in
// resources/standard/<robot>.yaml: the scripted operators' recordings on the thesis' courses
// (4.4.1; the operator knowledge bases of 5.3) and the automated evaluation of a behavior grid
// over obstacle scenes (4.4.2, Figure 4.7). Resumable: a recording that finished is not
// recorded again, and the generation skips its pairs done.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "adaptation/case_base.h"
#include "adaptation/knowledge_base.h"
#include "adaptation/library_config.h"
#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/generation/knowledge_generation.h"
#include "control/controller_file.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "core/yaml_reader.h"

namespace ebba::app {
namespace {

namespace fs = std::filesystem;
using adaptation::BehaviorLibrary;
using adaptation::LibraryConfig;

const char* kUsage =
    "ebba kb standard --robot R --library FILE [--scale quick|full] [--jobs N=1] [--seed N=0]\n"
    "                 [--recipe FILE.yaml] [--perception sensed|ground-truth]\n"
    "                 [--perception-pose truth|odometry]\n"
    "  Builds the robot's standard knowledge base from resources/standard/R.yaml (or --recipe):\n"
    "  every scripted operator of the recipe records on its course, then the recipe's grid for\n"
    "  the scale (quick: at most 20 minutes on 2 cores; full: thesis-sized) is evaluated over\n"
    "  its obstacle scenes, all into FILE (created if missing). Progress goes to stderr. Run it\n"
    "  again (with the same options) after an interruption: finished recordings and generated\n"
    "  pairs are kept. The perception options apply to the recordings and the generation\n"
    "  alike. A recording's `controller: {edr_inhibition, lift_guard_s, lift_guard_margin,\n"
    "  attitude_gain, gravity_com_rate}` (or the name of a controller file, relative to the\n"
    "  recipe) gives the controller options its operator drives with (ebba walk --help), the\n"
    "  generation's `controller:` those every generated pair walks with.";

struct Recording {
  std::string operator_name, track, schedule;
  long long seed = 0;
  // The controller options the operator drove with (`ebba record` arguments; none: the
  // thesis' controller).
  std::vector<std::string> controller_args;
};

struct Recipe {
  std::string file, description;
  std::vector<Recording> recordings;
  std::string scenarios;
  std::map<std::string, std::string> grids;  // scale -> grid file
  // generation.controller: the controller every generated pair walks with (the thesis' if none).
  control::ControllerOptions generation_control;
  // configurator.context_exponent: measured for this knowledge, stored in the library
  // (BehaviorLibrary::setContextExponent) for the case-based configurator.
  std::optional<double> context_exponent;
};

// Paths in a recipe are relative to its folder (as a schedule's preset paths are).
std::string relativeTo(const std::string& file, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() ? path : (fs::path(file).parent_path() / p).lexically_normal().string();
}

// A recording's or the generation's optional `controller:`: a map {edr_inhibition, lift_guard_s,
// lift_guard_margin, attitude_gain, gravity_com_rate} or the name of a controller file (README:
// Controller files; relative to the recipe, or a shipped one by its name), over the thesis'
// controller and checked as `ebba record` checks them (errors name the recipe's or the file's
// line and field). The options go into `options`; returned are the `ebba record` arguments that
// give them (controllerArgList: every option, resolved, so the recording needs no file).
std::vector<std::string> controllerEntryArgs(const std::string& recipe, const YamlNode& c,
                                             control::ControllerOptions* options = nullptr) {
  control::ControllerOptions o;
  if (c.isScalar()) {
    std::string f = relativeTo(recipe, c.asString());
    // A bare name that is no file beside the recipe names a shipped one, as --controller does.
    if (!pathExists(f) && c.asString().find('/') == std::string::npos) {
      const std::string shipped = control::controllerFilePath(c.asString());
      if (shipped != c.asString()) f = shipped;
    }
    if (!pathExists(f)) c.fail("no such controller file: " + f);
    control::applyControllerFile(f, o);
  } else {
    control::applyControllerYaml(c, o);
  }
  if (options) *options = o;
  return controllerArgList(o);
}

Recipe loadRecipe(const std::string& file) {
  const YamlNode y = YamlNode::loadFile(file);
  y.requireKnownKeys({"description", "recordings", "generation", "configurator"});
  Recipe r;
  r.file = file;
  r.description = y.get("description", std::string());
  const YamlNode recs = y["recordings"];
  if (!recs.isSequence() || recs.size() == 0) recs.fail("expected a non-empty list of recordings");
  for (size_t i = 0; i < recs.size(); ++i) {
    const YamlNode e = recs.at(i);
    e.requireKnownKeys({"operator", "track", "schedule", "seed", "controller"});
    Recording rec;
    rec.operator_name = e["operator"].asString();
    rec.track = e["track"].asString();
    rec.schedule = relativeTo(file, e["schedule"].asString());
    rec.seed = e.get("seed", 0);
    if (rec.seed < 0) e["seed"].fail("must be >= 0");
    if (!pathExists(rec.schedule)) e["schedule"].fail("no such file: " + rec.schedule);
    if (e.has("controller")) rec.controller_args = controllerEntryArgs(file, e["controller"]);
    for (const auto& o : r.recordings) {
      if (o.operator_name == rec.operator_name) e["operator"].fail("operator named twice");
    }
    r.recordings.push_back(rec);
  }
  const YamlNode g = y["generation"];
  g.requireKnownKeys({"scenarios", "grid", "controller"});
  r.scenarios = relativeTo(file, g["scenarios"].asString());
  if (!pathExists(r.scenarios)) g["scenarios"].fail("no such file: " + r.scenarios);
  const YamlNode grid = g["grid"];
  grid.requireKnownKeys({"quick", "full"});
  for (const char* scale : {"quick", "full"}) {
    const std::string f = relativeTo(file, grid[scale].asString());
    if (!pathExists(f)) grid[scale].fail("no such file: " + f);
    r.grids[scale] = f;
  }
  if (g.has("controller")) controllerEntryArgs(file, g["controller"], &r.generation_control);
  if (y.has("configurator")) {
    const YamlNode c = y["configurator"];
    c.requireKnownKeys({"context_exponent"});
    const double g = c["context_exponent"].asDouble();
    if (!adaptation::validContextExponent(g)) c["context_exponent"].fail("must be in [1, 1000]");
    r.context_exponent = g;
  }
  return r;
}

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

// The last line of a recording's log that starts with `prefix` (the summary `ebba record` prints).
std::string lastLine(const std::string& log, const std::string& prefix) {
  std::ifstream in(log);
  std::string line, found;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) found = line;
  }
  return found;
}

struct Child {
  pid_t pid = -1;
  size_t index = 0;
  std::chrono::steady_clock::time_point started;
};

// Records recipe entry `i` in a forked child: `ebba record` into its own library, its output in
// the log. A recording's library is complete once the child exits 0 (then `.done` is written);
// anything else is removed and recorded again on the next run.
pid_t startRecording(const std::string& robot, const Recording& rec, const std::string& lib,
                     const std::string& log, const std::vector<std::string>& perception) {
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("kb standard: fork failed");
  if (pid > 0) return pid;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  int rc = 1;
  try {
    std::vector<std::string> a = {
        "--robot",    robot,        "--track",    rec.track,
        "--library",  lib,          "--operator", rec.operator_name,
        "--schedule", rec.schedule, "--seed",     std::to_string(rec.seed),
        "--label",    "standard"};
    a.insert(a.end(), perception.begin(), perception.end());
    a.insert(a.end(), rec.controller_args.begin(), rec.controller_args.end());
    rc = commandRegistry()["record"].run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "record: error: %s\n", e.what());
    rc = 2;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(rc);
}

void removeLibrary(const std::string& lib) {
  std::error_code ec;
  for (const char* s : {"", "-wal", "-shm"}) fs::remove(lib + s, ec);
}

struct StandardRequest {
  std::string robot, library, scale, robot_name, recipe_file;
  int jobs = 1;
  long long seed = 0;
  // Where the context of every recording and generated experience comes from (README:
  // Perception); a library is best queried with the perception it was recorded with.
  EvaluationOptions evaluation;
};

StandardRequest parse(const std::vector<std::string>& argv) {
  Args args(argv, "kb standard");
  StandardRequest r;
  r.robot = args.required("robot");
  r.library = args.required("library");
  r.scale = args.str("scale", "quick");
  r.jobs = static_cast<int>(args.integer("jobs", 1, 1, 256));
  r.seed = args.integer("seed", 0, 0, (1LL << 53));
  r.robot_name = fs::path(resolveRobotDir(r.robot)).filename().string();
  r.recipe_file = args.str("recipe", "");
  perceptionArgs(args, "kb standard", r.evaluation);
  args.finish();
  if (r.scale != "quick" && r.scale != "full")
    throw InputError("kb standard: --scale must be quick or full, got '" + r.scale + "'");
  if (r.recipe_file.empty()) {
    r.recipe_file = resourceRoot() + "/standard/" + r.robot_name + ".yaml";
    if (!pathExists(r.recipe_file)) {
      throw InputError("kb standard: no standard recipe for robot '" + r.robot_name + "' (" +
                       r.recipe_file + "); give one with --recipe FILE.yaml");
    }
  }
  return r;
}

// The library: another robot's is refused before anything runs; a missing one is created.
void openOrCreate(const StandardRequest& r) {
  if (fs::exists(r.library)) {
    BehaviorLibrary::open(r.library, r.robot_name);
    return;
  }
  const std::string configFile = LibraryConfig::fileFor(r.robot_name);
  std::ifstream in(configFile);
  std::stringstream text;
  text << in.rdbuf();
  BehaviorLibrary::create(r.library, LibraryConfig::loadFile(configFile), text.str());
}

// Each recording's library under LIB.standard/ (into `libs`); those done before (a .done mark
// beside them) are skipped, the others start afresh. Returns the recordings to make.
std::vector<size_t> planRecordings(const StandardRequest& r, const Recipe& recipe,
                                   std::vector<std::string>& libs) {
  const fs::path work = r.library + ".standard";
  fs::create_directories(work);
  libs.assign(recipe.recordings.size(), "");
  std::vector<size_t> todo;
  for (size_t i = 0; i < recipe.recordings.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%02zu_", i + 1);
    libs[i] = (work / (name + recipe.recordings[i].operator_name + ".ebba")).string();
    if (fs::exists(libs[i] + ".done")) {
      std::fprintf(stderr, "kb standard: recording %zu/%zu (%s on %s) was done before\n", i + 1,
                   libs.size(), recipe.recordings[i].operator_name.c_str(),
                   recipe.recordings[i].track.c_str());
    } else {
      removeLibrary(libs[i]);
      todo.push_back(i);
    }
  }
  return todo;
}

// Step 1: the recordings, up to `jobs` at a time, each into its own library under
// LIB.standard/ (`libs`), those done before skipped. 0, 130 (interrupted) or 4 (failed).
int recordAll(const StandardRequest& r, const Recipe& recipe, std::vector<std::string>& libs) {
  const std::vector<std::string> perception = perceptionArgList(r.evaluation);
  const std::vector<size_t> todo = planRecordings(r, recipe, libs);
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  struct sigaction oldInt {
  }, oldTerm{};
  sigaction(SIGINT, &sa, &oldInt);
  sigaction(SIGTERM, &sa, &oldTerm);
  std::vector<Child> running;
  size_t next = 0, failed = 0;
  bool forwarded = false;
  while ((next < todo.size() && !g_stop) || !running.empty()) {
    while (!g_stop && next < todo.size() && running.size() < static_cast<size_t>(r.jobs)) {
      const size_t i = todo[next++];
      const Recording& rec = recipe.recordings[i];
      std::fprintf(stderr, "kb standard: recording %zu/%zu: %s on %s (%s) ...\n", i + 1,
                   libs.size(), rec.operator_name.c_str(), rec.track.c_str(),
                   fs::path(rec.schedule).filename().c_str());
      running.push_back({startRecording(r.robot, rec, libs[i], libs[i] + ".log", perception), i,
                         std::chrono::steady_clock::now()});
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno != EINTR) break;
      // A SIGTERM to this process alone reaches the recordings too (Ctrl-C reaches the whole
      // process group by itself); their libraries are removed below and recorded again.
      if (g_stop && !forwarded) {
        for (const Child& c : running) ::kill(c.pid, SIGTERM);
        forwarded = true;
      }
      continue;
    }
    for (auto it = running.begin(); it != running.end(); ++it) {
      if (it->pid != pid) continue;
      const size_t i = it->index;
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - it->started).count();
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (ok) {
        std::ofstream(libs[i] + ".done") << lastLine(libs[i] + ".log", "recorded") << "\n";
        std::fprintf(stderr, "kb standard: recording %zu/%zu done in %.0f s: %s\n", i + 1,
                     libs.size(), s, lastLine(libs[i] + ".log", "recorded").c_str());
      } else {
        ++failed;
        removeLibrary(libs[i]);
        std::fprintf(stderr, "kb standard: recording %zu/%zu (%s) failed (log: %s.log): %s\n",
                     i + 1, libs.size(), recipe.recordings[i].operator_name.c_str(),
                     libs[i].c_str(), lastLine(libs[i] + ".log", "record").c_str());
      }
      running.erase(it);
      break;
    }
  }
  sigaction(SIGINT, &oldInt, nullptr);
  sigaction(SIGTERM, &oldTerm, nullptr);
  if (g_stop) {
    std::fprintf(stderr, "kb standard: interrupted; run the same command again to continue\n");
    return 130;
  }
  if (failed > 0) {
    std::fprintf(stderr, "kb standard: %zu recording(s) failed; nothing merged\n", failed);
    return 4;
  }
  return 0;
}

// Step 3: the generation over the obstacle scenes (resumable by itself).
GenerationSummary generate(const StandardRequest& r, const Recipe& recipe) {
  GenerationOptions o;
  o.robot = r.robot;
  o.grid_file = recipe.grids.at(r.scale);
  o.scenarios_file = recipe.scenarios;
  o.library = r.library;
  o.jobs = r.jobs;
  o.seed = static_cast<std::uint64_t>(r.seed);
  o.label = "standard";
  o.evaluation = r.evaluation;
  o.control = recipe.generation_control;
  KnowledgeGeneration gen(o);
  std::fprintf(stderr, "kb standard: generating %zu behaviors x %zu scenes (%s, %s)\n",
               gen.behaviors().count(), gen.scenes().count(),
               fs::path(o.grid_file).filename().c_str(),
               fs::path(o.scenarios_file).filename().c_str());
  return gen.run();
}

int cmdKbStandard(const std::vector<std::string>& argv) {
  const StandardRequest r = parse(argv);
  const Recipe recipe = loadRecipe(r.recipe_file);
  const auto t0 = std::chrono::steady_clock::now();
  openOrCreate(r);
  std::vector<std::string> libs;
  if (const int rc = recordAll(r, recipe, libs)) return rc;
  // Step 2: the recordings into the library: one transaction; a repeated merge adds nothing
  // twice.
  {
    BehaviorLibrary lib = BehaviorLibrary::open(r.library, r.robot_name);
    const auto counts = lib.mergeFrom(libs);
    std::fprintf(stderr, "kb standard: merged %lld recorded experiences into %s\n",
                 static_cast<long long>(counts.total_added), r.library.c_str());
  }
  const GenerationSummary s = generate(r, recipe);
  if (s.interrupted) {
    std::fprintf(stderr, "kb standard: interrupted; run the same command again to continue\n");
    return 130;
  }
  adaptation::ExperienceFilter all;
  all.all_setups = true;
  BehaviorLibrary done = BehaviorLibrary::open(r.library, r.robot_name);
  if (recipe.context_exponent) {
    done.setContextExponent(*recipe.context_exponent);
    std::fprintf(stderr, "kb standard: context exponent %g stored (the recipe's)\n",
                 *recipe.context_exponent);
  }
  const long long total = done.experienceCount(all);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "standard knowledge base (%s, %s): %zu recordings, %lld generated experiences in %zu "
      "pairs (%zu without experience, %zu failed); %lld experiences in %s; %.0f s\n",
      r.robot_name.c_str(), r.scale.c_str(), recipe.recordings.size(), s.experiences, s.pairs_done,
      s.pairs_empty, s.pairs_failed, total, r.library.c_str(), wall);
  return s.pairs_failed > 0 ? 4 : 0;
}

}  // namespace

EBBA_COMMAND("kb standard", "a robot's standard knowledge base: recordings and generation", kUsage,
             cmdKbStandard);

}  // namespace ebba::app
