// `ebba kb standard` (the standard knowledge bases): recordings and generation of a recipe land
// in one library, a second run adds nothing, and a bad recipe names its file and line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "adaptation/knowledge_base.h"
#include "app/generation/knowledge_generation.h"
#include "cli_run.h"

namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(EBBA_TEST_DATA_DIR) + "/../../app/data/standard";

fs::path freshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("ebba_test_standard_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Experiences of the library (of one operator, if given).
long long experiences(const std::string& lib, const std::string& op = "") {
  const CliResult r = runCli(
      "kb stats --library " + lib + (op.empty() ? "" : " --operator " + op) + " --json", false);
  EXPECT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  long long n = 0;
  for (const auto& t : j["totals"]) n += t["experiences"].get<long long>();
  return n;
}

}  // namespace

TEST(KbStandard, RecordsAndGeneratesIntoOneLibraryAndResumesWithoutDuplicates) {
  const fs::path d = freshDir("run");
  const std::string lib = (d / "std.ebba").string();
  const std::string cmd = "kb standard --robot hexapod --library " + lib + " --recipe " + kData +
                          "/recipe.yaml --jobs 2";
  const CliResult first = runCli(cmd);
  ASSERT_EQ(first.status, 0) << first.out;
  EXPECT_NE(first.out.find("recording 2/2 done"), std::string::npos) << first.out;
  // Both operators' recordings and the generation (operator "generator") are in the library.
  const long long total = experiences(lib);
  const long long opA = experiences(lib, "short_a"), opB = experiences(lib, "short_b");
  const long long generated = experiences(lib, "generator");
  EXPECT_GT(opA, 0);
  EXPECT_GT(opB, 0);
  EXPECT_GT(generated, 0);
  EXPECT_EQ(opA + opB + generated, total);
  // The recipe's context exponent is the library's (kb stats shows it).
  const CliResult stats = runCli("kb stats --library " + lib + " --json", false);
  ASSERT_EQ(stats.status, 0) << stats.out;
  EXPECT_EQ(nlohmann::json::parse(stats.out)["context_exponent"].get<double>(), 7.5);
  // Again: every recording was done before, every pair too; nothing is stored twice.
  const CliResult second = runCli(cmd);
  ASSERT_EQ(second.status, 0) << second.out;
  EXPECT_NE(second.out.find("recording 1/2 (short_a on flat) was done before"), std::string::npos)
      << second.out;
  EXPECT_EQ(experiences(lib), total);
  fs::remove_all(d);
}

// The roughness of every experience of the library, per operator, from its CSV export.
std::map<std::string, std::vector<double>> roughnessByOperator(const std::string& lib) {
  const std::string csv = lib + ".csv";
  const CliResult r = runCli("kb export --library " + lib + " --out " + csv);
  EXPECT_EQ(r.status, 0) << r.out;
  std::ifstream in(csv);
  std::string line;
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> out;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ls(l);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    return f;
  };
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = split(line);
      continue;
    }
    const auto f = split(line);
    const auto col = [&](const std::string& name) {
      const auto it = std::find(header.begin(), header.end(), name);
      EXPECT_NE(it, header.end()) << name;
      return static_cast<size_t>(it - header.begin());
    };
    out[f.at(col("operator"))].push_back(std::stod(f.at(col("roughness [%]"))));
  }
  return out;
}

TEST(KbStandard, PerceptionReachesTheRecordingsAndTheGeneration) {
  const fs::path d = freshDir("perception");
  auto build = [&](const std::string& name, const std::string& perception) {
    const std::string lib = (d / name).string();
    const CliResult r = runCli("kb standard --robot hexapod --library " + lib + " --recipe " +
                               kData + "/recipe.yaml --jobs 2" + perception);
    EXPECT_EQ(r.status, 0) << r.out;
    return roughnessByOperator(lib);
  };
  // Ground truth: the recordings on flat ground are exactly smooth. Sensed: the map's noise
  // makes every one of them a little rough, recordings and generated pairs alike.
  const auto truth = build("truth.ebba", "");
  const auto sensed = build("sensed.ebba", " --perception sensed");
  for (const char* op : {"short_a", "short_b", "generator"}) {
    ASSERT_TRUE(truth.count(op) && sensed.count(op)) << op;
    EXPECT_EQ(truth.at(op).size(), sensed.at(op).size()) << op;
    const double most = *std::max_element(sensed.at(op).begin(), sensed.at(op).end());
    EXPECT_GT(most, 0.1) << op;
  }
  for (const char* op : {"short_a", "short_b"}) {
    for (double r : truth.at(op)) EXPECT_EQ(r, 0.0) << op;
  }
  const CliResult bad = runCli("kb standard --robot hexapod --library " + (d / "x.ebba").string() +
                               " --perception lidar");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("--perception must be sensed or ground-truth, got 'lidar'"),
            std::string::npos)
      << bad.out;
  EXPECT_FALSE(fs::exists(d / "x.ebba"));
  fs::remove_all(d);
}

// The generation's `controller:` is what every generated pair walks with: the library's
// generated sessions are the pairs of a generation with those options, none of one without.
TEST(KbStandard, TheGenerationsControllerReachesEveryPair) {
  const fs::path d = freshDir("controller");
  const std::string recipe = (d / "recipe.yaml").string();
  // The generation's controller as a controller file, named relative to the recipe.
  fs::create_directories(d / "controllers");
  std::ofstream(d / "controllers" / "rough.yaml")
      << "edr_inhibition: corner\nlift_guard_s: 1.0\nattitude_gain: 0.5\n";
  std::ofstream(recipe) << "recordings:\n  - {operator: a, track: flat, schedule: " << kData
                        << "/short_schedule.yaml}\n"
                        << "generation: {scenarios: " << kData
                        << "/scenes.yaml, grid: {quick: " << kData << "/grid.yaml, full: " << kData
                        << "/grid.yaml},\n"
                        << "  controller: controllers/rough.yaml}\n";
  const std::string lib = (d / "std.ebba").string();
  const CliResult r =
      runCli("kb standard --robot hexapod --library " + lib + " --recipe " + recipe + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.out;
  std::set<std::string> stored;
  {
    const auto l = ebba::adaptation::BehaviorLibrary::open(lib);
    ebba::adaptation::ExperienceFilter f;
    f.setup = "sim";
    for (const auto& e : l.experiences(f)) {
      if (e.operator_name == "generator") stored.insert(e.session);
    }
  }
  ASSERT_FALSE(stored.empty());
  // 0: the thesis' controller, 1: the corner rule and the guard, 2: those and the attitude gain.
  auto keys = [&](int options) {
    ebba::app::GenerationOptions o;
    o.robot = "hexapod";
    o.grid_file = kData + "/grid.yaml";
    o.scenarios_file = kData + "/scenes.yaml";
    o.library = (d / "unused.ebba").string();
    o.label = "standard";
    if (options >= 1) {
      o.control.edr_inhibition = ebba::control::EdrInhibitionRule::Corner;
      o.control.lift_guard_s = 1.0;
    }
    if (options >= 2) o.control.attitude_gain = 0.5;
    std::set<std::string> k;
    const ebba::app::KnowledgeGeneration gen(o);
    for (const auto& u : gen.units()) k.insert(u.key);
    return k;
  };
  const std::set<std::string> recipe_keys = keys(2), guarded = keys(1), thesis = keys(0);
  for (const auto& s : stored) {
    EXPECT_EQ(recipe_keys.count(s), 1u) << s;
    EXPECT_EQ(guarded.count(s), 0u) << s;
    EXPECT_EQ(thesis.count(s), 0u) << s;
  }
  fs::remove_all(d);
}

TEST(KbStandard, BadRecipesAndLibrariesAreErrors) {
  const fs::path d = freshDir("bad");
  const std::string recipe = (d / "recipe.yaml").string();
  std::ofstream(recipe) << "recordings:\n"
                           "  - {operator: a, track: flat, schedule: "
                        << kData << "/short_schedule.yaml}\n"
                        << "  - {operator: b, track: flat, schedule: missing.yaml}\n"
                        << "generation: {scenarios: " << kData
                        << "/scenes.yaml, grid: {quick: " << kData << "/grid.yaml, full: " << kData
                        << "/grid.yaml}}\n";
  CliResult r = runCli("kb standard --robot hexapod --library " + (d / "x.ebba").string() +
                       " --recipe " + recipe);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(recipe + ":3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("missing.yaml"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "x.ebba"));  // nothing created for a recipe that cannot run
  // A context exponent outside [1, 1000] names the recipe's line and the field.
  std::ofstream(recipe, std::ios::app) << "configurator: {context_exponent: 0.5}\n";
  {
    std::string text;
    std::ifstream in(recipe);
    std::getline(in, text, '\0');
    text.replace(text.find("missing.yaml"), 12, kData + "/short_schedule.yaml");
    std::ofstream(recipe) << text;
  }
  r = runCli("kb standard --robot hexapod --library " + (d / "x.ebba").string() + " --recipe " +
             recipe);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(recipe + ":5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("configurator.context_exponent"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "x.ebba"));
  // One recording and the generation, each with `extra` inside its braces; then kb standard.
  const auto writeRecipe = [&](const std::string& recordingExtra,
                               const std::string& generationExtra) {
    std::ofstream(recipe) << "recordings:\n"
                             "  - {operator: a, track: flat, schedule: "
                          << kData << "/short_schedule.yaml" << recordingExtra << "}\n"
                          << "generation: {scenarios: " << kData
                          << "/scenes.yaml, grid: {quick: " << kData
                          << "/grid.yaml, full: " << kData << "/grid.yaml}" << generationExtra
                          << "}\n";
  };
  const auto standard = [&] {
    return runCli("kb standard --robot hexapod --library " + (d / "x.ebba").string() +
                  " --recipe " + recipe);
  };
  // A recording's controller options are checked as `ebba record` checks them, naming the
  // recipe's line and the field; a controller file that is not there names the recipe's line.
  for (const auto& [controller, message] :
       {std::pair<std::string, std::string>{"{edr_inhibition: diagonal}",
                                            "edr_inhibition': must be axes or corner"},
        {"{lift_guard_s: 20}", "lift_guard_s': must be a number from 0 to 10"},
        {"{attitude_gain: 1.5}", "attitude_gain': must be a number from 0 to 1"},
        {"{gravity_com_rate: fast}", "gravity_com_rate"},
        {"{lift_guard: 1}", "lift_guard"},
        {"no_such_controller.yaml", "no such controller file"}}) {
    writeRecipe(",\n     controller: " + controller, "");
    r = standard();
    EXPECT_EQ(r.status, 2) << controller << r.out;
    EXPECT_NE(r.out.find(recipe + ":3"), std::string::npos) << controller << r.out;
    EXPECT_NE(r.out.find("controller"), std::string::npos) << controller << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << controller << r.out;
    EXPECT_FALSE(fs::exists(d / "x.ebba"));
  }
  // So are the generation's, naming its line.
  writeRecipe("", ",\n  controller: {lift_guard_s: -1}");
  r = standard();
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(recipe + ":4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lift_guard_s': must be a number from 0 to 10"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "x.ebba"));
  // A controller file's own errors name the file's line.
  const std::string bad = (d / "bad_controller.yaml").string();
  std::ofstream(bad) << "lift_guard_s: 1\nattitude_gain: 3\n";
  writeRecipe(", controller: bad_controller.yaml", "");
  r = standard();
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(bad + ":2: field 'attitude_gain'"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "x.ebba"));
  // A bare name finds a shipped controller file: what stops this recipe is the line after it.
  writeRecipe(", controller: quadruped_rough", "");
  std::ofstream(recipe, std::ios::app) << "configurator: {context_exponent: 0.5}\n";
  r = standard();
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(recipe + ":4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("configurator.context_exponent"), std::string::npos) << r.out;
  // The shipped recipes load (their controller files with them): what stops these is the
  // library of the other robot, not the recipe.
  const std::string hex = (d / "hex.ebba").string();
  ASSERT_EQ(runCli("kb create --robot hexapod --library " + hex).status, 0);
  r = runCli("kb standard --robot quadruped --library " + hex);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("the library is for robot 'hexapod', not 'quadruped'"), std::string::npos)
      << r.out;
  // A library of the other robot is refused before anything runs.
  const std::string quad = (d / "quad.ebba").string();
  ASSERT_EQ(runCli("kb create --robot quadruped --library " + quad).status, 0);
  r = runCli("kb standard --robot hexapod --library " + quad + " --recipe " + kData +
             "/recipe.yaml");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("quadruped"), std::string::npos) << r.out;
  r = runCli("kb standard --robot hexapod --library " + quad + " --scale huge");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--scale"), std::string::npos) << r.out;
  fs::remove_all(d);
}
