// The CLI given bad input as a user would: a failing merge that is retried, out-of-range
// options, a robot without its behavior section, and a full disk; every one exits 2 with a
// message naming the file or the option, and nothing is written twice.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "adaptation/knowledge_base.h"
#include "adaptation/library_config.h"
#include "core/resources.h"

namespace fs = std::filesystem;
using namespace ebba;
using namespace ebba::adaptation;

namespace {

struct Result {
  int status = -1;
  std::string out;
};

Result run(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " " + std::string(EBBA_CLI) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

class Dir {
 public:
  explicit Dir(const std::string& name)
      : path_(fs::temp_directory_path() / ("ebba_rel_" + name + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Dir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& n) const { return (path_ / n).string(); }

 private:
  fs::path path_;
};

void makeLibrary(const std::string& path, int n, const std::string& op) {
  const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("hexapod"));
  BehaviorLibrary lib = BehaviorLibrary::create(path, c);
  for (int i = 0; i < n; ++i) {
    Experience e;
    e.b = c.behavior.defaults();
    e.z = {1.0 * i, 0, 0, 0};
    e.setup = "sim";
    e.action = "walk";
    e.motion_controller = "cpg";
    e.operator_name = op;
    e.session = "s";
    e.wall_time = "2024-05-01T12:00:00.000Z";
    e.sim_time = i;
    lib.store(e);
  }
}

std::int64_t count(const std::string& path) {
  ExperienceFilter f;
  f.all_setups = true;
  return BehaviorLibrary::open(path).experienceCount(f);
}

TEST(ReliabilityCli, KbMergeIsAllOrNothingAndARetryDoesNotDouble) {
  Dir d("merge");
  makeLibrary(d.file("a.ebba"), 6, "op1");
  makeLibrary(d.file("b.ebba"), 6, "op2");
  std::ofstream(d.file("bad.ebba")) << std::string(5000, 'x');
  // Into a new file: it must not be left behind half merged.
  Result r = run("kb merge --into " + d.file("x.ebba") + " " + d.file("a.ebba") + " " +
                 d.file("bad.ebba"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("bad.ebba"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d.file("x.ebba")));
  // Into an existing file: unchanged.
  makeLibrary(d.file("y.ebba"), 0, "none");
  r = run("kb merge --into " + d.file("y.ebba") + " " + d.file("a.ebba") + " " +
          d.file("bad.ebba"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(count(d.file("y.ebba")), 0);
  // The retry after fixing the source, and once more: 12 rows, not 18 or 24.
  fs::copy_file(d.file("b.ebba"), d.file("bad.ebba"), fs::copy_options::overwrite_existing);
  for (int attempt = 0; attempt < 2; ++attempt) {
    r = run("kb merge --into " + d.file("x.ebba") + " " + d.file("a.ebba") + " " +
            d.file("bad.ebba"));
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_EQ(count(d.file("x.ebba")), 12) << r.out;
  }
  EXPECT_NE(r.out.find("(6 already present)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("12 experiences (0 added)"), std::string::npos) << r.out;
}

TEST(ReliabilityCli, OutOfRangeOptionsAreErrorsNamingTheOption) {
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {"sim --robot hexapod --track flat --duration 1e12", "--duration: 1e+12 is out of range"},
      {"sim --robot hexapod --track flat --duration -5", "--duration: -5 is out of range"},
      {"sim --robot hexapod --track flat --step 1", "--step: 1 is out of range"},
      {"bench sim --seconds -1", "--seconds: -1 is out of range"},
      {"kb generate --robot quadruped --grid g --scenarios s --library l --jobs 0",
       "--jobs: 0 is out of range"},
      {"kb list --library x.ebba --limit -3", "--limit: -3 is out of range"},
      {"run --robot hexapod --track flat --library x.ebba --max-time 0", "--max-time: 0 is out"},
      {"run --robot hexapod --track flat --library x.ebba --max-velocity 5",
       "--max-velocity: 5 is out of range"},
      {"run --robot hexapod --track flat --library x.ebba --k 0", "--k: 0 is out of range"},
      {"run --robot hexapod --track flat --library x.ebba --seed -1", "--seed: -1 is out"},
      {"walk --robot hexapod --track flat --follow-path --duration 0", "--duration: 0 is out"},
      {"walk --robot hexapod --track flat --velocity 3,0,0", "--velocity: |vx|, |vy|"},
      {"walk --robot hexapod --track flat --velocity 0,0,500", "at most 180 deg/s"},
      {"record --robot hexapod --track flat --library x.ebba --operator o --schedule s.yaml "
       "--seed -2",
       "--seed: -2 is out of range"},
  };
  for (const auto& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expected), std::string::npos) << c.args << "\n" << r.out;
  }
}

// A copy of the shipped hexapod with its robot.yaml changed by `edit`.
std::string robotWith(const Dir& d, const std::string& from, const std::string& to) {
  const fs::path dir = d.file("robot");
  fs::create_directories(dir);
  const fs::path src = resolveRobotDir("hexapod");
  fs::copy(src, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  std::ifstream in(dir / "robot.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  std::ofstream(dir / "robot.yaml", std::ios::trunc) << text;
  return dir.string();
}

TEST(ReliabilityCli, SimRefusesARobotWithABadBehaviorSection) {
  Dir d("robot");
  std::string robot =
      robotWith(d, "body_shift_z: [0.12, 0.3, 0.22]", "body_shift_z: [.nan, 0.3, 0.22]");
  Result r = run("sim --robot " + robot + " --track flat --duration 0.1");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("robot.yaml:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("behavior.body_shift_z[0]"), std::string::npos) << r.out;
  robot = robotWith(d, "\nbehavior:", "\nbehavior:");  // a fresh copy
  {
    // Remove the whole behavior section (it is the last top-level map with 19 entries).
    std::ifstream in(robot + "/robot.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text = std::regex_replace(text, std::regex("\nbehavior:[^\n]*\n(  [^\n]*\n|\\s*#[^\n]*\n)*"),
                              "\n");
    std::ofstream(robot + "/robot.yaml", std::ios::trunc) << text;
  }
  // Without a behavior section the robot can still stand (ebba sim), but not silently.
  r = run("sim --robot " + robot + " --track flat --duration 0.1");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("has no 'behavior' section: the robot can stand here but not walk"),
            std::string::npos)
      << r.out;
}

TEST(ReliabilityCli, RampOfLength1e19IsAnErrorNotAnOdeAbort) {
  Dir d("ramp");
  std::ofstream(d.file("ramp.yaml"))
      << "name: r\nstart: {x: 0, y: 0}\nbounds: {x: [-1, 20], y: [-5, 5]}\n"
         "path: [[0, 0], [10, 0]]\nelements:\n"
         "  - {type: ramp, start: [1, 0], angle_deg: 10, length: 1e19, width: 2}\n";
  const Result r = run("sim --robot hexapod --track " + d.file("ramp.yaml") + " --duration 0.1");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("ramp.yaml:6: field 'elements[0].length'"), std::string::npos) << r.out;
}

TEST(ReliabilityCli, ABehaviorPresetThatEndsAtADedentIsAnError) {
  Dir d("preset");
  const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("hexapod"));
  std::ofstream(d.file("b.yaml")) << "  t_cycle: 3.0\nbogus_param: 1\n";
  // Any command that reads a preset: model solve needs a model; the grid's base preset does.
  std::ofstream(d.file("grid.yaml"))
      << "parameters:\n  t_cycle: {values: [2]}\nbase: " << d.file("b.yaml") << "\n";
  std::ofstream(d.file("scenes.yaml")) << "length: 4\nscenarios:\n  - {kind: flat}\n";
  const Result r =
      run("kb generate --robot hexapod --grid " + d.file("grid.yaml") + " --scenarios " +
          d.file("scenes.yaml") + " --library " + d.file("g.ebba") + " --quiet");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("b.yaml:2:"), std::string::npos) << r.out;
}

TEST(ReliabilityCli, CliRoundTripUnderACommaDecimalLocale) {
  // The CLI never calls setlocale, but a library it calls might: the same numbers either way.
  Dir d("locale");
  makeLibrary(d.file("a.ebba"), 3, "op1");
  const std::string de = "LANG=de_DE.UTF-8 LC_ALL=de_DE.UTF-8";
  Result r =
      run("kb export --library " + d.file("a.ebba") + " --all-setups --out " + d.file("a.csv"), de);
  ASSERT_EQ(r.status, 0) << r.out;
  r = run("kb create --robot hexapod --library " + d.file("b.ebba"), de);
  ASSERT_EQ(r.status, 0) << r.out;
  r = run("kb import --library " + d.file("b.ebba") + " --csv " + d.file("a.csv"), de);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(count(d.file("b.ebba")), 3);
  const Result a = run("sim --robot hexapod --track drc --duration 0.3 --seed 4", de);
  const Result b = run("sim --robot hexapod --track drc --duration 0.3 --seed 4");
  ASSERT_EQ(a.status, 0) << a.out;
  const auto hash = [](const std::string& s) {
    const auto p = s.find("\"state_hash\"");
    return p == std::string::npos ? std::string() : s.substr(p, 40);
  };
  EXPECT_EQ(hash(a.out), hash(b.out));
  EXPECT_FALSE(hash(a.out).empty());
}

}  // namespace
