#include "test/fuzz/fuzz_targets.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "adaptation/experience_csv.h"
#include "adaptation/knowledge_base.h"
#include "adaptation/performance_model.h"
#include "adaptation/sogpr.h"
#include "app/generation/behavior_generator.h"
#include "app/generation/scenario_generator.h"
#include "app/station/record_schedule.h"
#include "app/station/velocity_profile.h"
#include "control/behavior.h"
#include "control/controller_file.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "core/robot_description.h"
#include "core/yaml_reader.h"
#include "sim/track.h"

namespace ebba::fuzz {
namespace {

namespace fs = std::filesystem;

std::string text(const std::uint8_t* d, std::size_t n) {
  return std::string(reinterpret_cast<const char*>(d), n);
}

// A private folder for inputs that parsers only read from files (removed at exit).
const fs::path& workDir() {
  static const fs::path dir = [] {
    fs::path p = fs::temp_directory_path() / ("ebba_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup;
  return dir;
}

std::string writeFile(const std::string& name, const std::uint8_t* d, std::size_t n) {
  const fs::path p = workDir() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(d), static_cast<std::streamsize>(n));
  return p.string();
}

const control::BehaviorSchema& hexapodSchema() {
  static const control::BehaviorSchema s =
      control::BehaviorSchema::fromRobot(loadRobotDescription(resolveRobotDir("hexapod")));
  return s;
}

void robotYaml(const std::uint8_t* d, std::size_t n) {
  // The hexapod's folder with the input as its robot.yaml (the URDF stays the shipped one).
  const fs::path dir = workDir() / "robot";
  if (!fs::exists(dir / "robot.urdf")) {
    fs::create_directories(dir);
    fs::copy_file(fs::path(resolveRobotDir("hexapod")) / "robot.urdf", dir / "robot.urdf");
  }
  std::ofstream(dir / "robot.yaml", std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(d), static_cast<std::streamsize>(n));
  const RobotDescription r = loadRobotDescription(dir.string());
  control::BehaviorSchema::fromRobot(r);
}

void track(const std::uint8_t* d, std::size_t n) {
  sim::loadTrack(YamlNode::loadString(text(d, n), (workDir() / "track.yaml").string()));
}

void behaviorPreset(const std::uint8_t* d, std::size_t n) {
  const control::BehaviorSchema& s = hexapodSchema();
  std::vector<control::ClampReport> report;
  s.fromPreset(YamlNode::loadString(text(d, n), "preset.yaml"), s.defaults(), &report);
}

// A controller file (--controller FILE): accepted values lie in the command lines' ranges, and
// a refused file changes nothing.
void controllerFile(const std::uint8_t* d, std::size_t n) {
  using namespace control;
  ControllerOptions o;
  const ControllerOptions before = o;
  try {
    applyControllerYaml(YamlNode::loadString(text(d, n), "controller.yaml"), o);
  } catch (const InputError&) {
    if (o.edr_inhibition != before.edr_inhibition || o.lift_guard_s != before.lift_guard_s ||
        o.lift_guard_margin != before.lift_guard_margin ||
        o.attitude_gain != before.attitude_gain || o.gravity_com_rate != before.gravity_com_rate)
      throw std::logic_error("a refused controller file changed the options");
    throw;
  }
  const auto in = [](double v, OptionRange r) { return v >= r.lo && v <= r.hi; };
  if (!in(o.lift_guard_s, kLiftGuardRange) || !in(o.lift_guard_margin, kLiftGuardMarginRange) ||
      !in(o.attitude_gain, kAttitudeGainRange) || !in(o.gravity_com_rate, kGravityComRateRange))
    throw std::logic_error("a controller file with a value out of its range was accepted");
}

void recordSchedule(const std::uint8_t* d, std::size_t n) {
  app::RecordSchedule::load(writeFile("schedule.yaml", d, n), hexapodSchema());
}

void velocityProfile(const std::uint8_t* d, std::size_t n) {
  const app::VelocityProfile p = app::VelocityProfile::load(writeFile("profile.yaml", d, n));
  if (!p.steps.empty() && !(p.duration_s > p.steps.back().at_s))
    throw std::logic_error("a profile that ends before its last step was accepted");
}

void generationGrid(const std::uint8_t* d, std::size_t n) {
  const auto g = app::BehaviorGenerator::fromYaml(YamlNode::loadString(text(d, n), "grid.yaml"),
                                                  hexapodSchema());
  if (g.count() > 0) g.behavior(g.count() - 1, 1);
}

void generationScenarios(const std::uint8_t* d, std::size_t n) {
  const auto s = app::ScenarioGenerator::fromYaml(YamlNode::loadString(text(d, n), "scenes.yaml"));
  if (s.count() > 0) s.track(0);
}

void experiencesCsv(const std::uint8_t* d, std::size_t n) {
  static adaptation::BehaviorLibrary lib = adaptation::BehaviorLibrary::create(
      (workDir() / "csv.ebba").string(),
      adaptation::LibraryConfig::loadFile(adaptation::LibraryConfig::fileFor("hexapod")));
  std::istringstream in(text(d, n));
  for (const auto& row : adaptation::readExperienceCsv(in, "experiences.csv")) {
    lib.validateImported(row.experience);
  }
}

void sogprModel(const std::uint8_t* d, std::size_t n) {
  const adaptation::Sogpr m = adaptation::Sogpr::fromBytes(text(d, n), "model.sogpr");
  Eigen::VectorXd mean(m.outputDim()), var(m.outputDim());
  m.predict(Eigen::VectorXd::Zero(m.inputDim()), mean, var);
}

void performanceModel(const std::uint8_t* d, std::size_t n) {
  adaptation::PerformanceModel::load(writeFile("model.pmodel", d, n));
}

void libraryOpen(const std::uint8_t* d, std::size_t n) {
  const std::string p = writeFile("library.ebba", d, n);
  std::error_code ec;
  fs::remove(p + "-wal", ec);
  fs::remove(p + "-shm", ec);
  const adaptation::BehaviorLibrary lib = adaptation::BehaviorLibrary::open(p);
  adaptation::ExperienceFilter all;
  all.all_setups = true;
  lib.experiences(all);
  lib.statsPerKnowledgeBase(all);
}

}  // namespace

const std::vector<TargetInfo>& targets() {
  static const std::vector<TargetInfo> t = {
      {"robot_yaml", robotYaml, "core/robot_description (robot.yaml) + behavior schema"},
      {"track", track, "sim/track (track YAML)"},
      {"behavior_preset", behaviorPreset, "control/behavior (behavior preset YAML)"},
      {"controller_file", controllerFile, "control/controller_file (--controller FILE)"},
      {"record_schedule", recordSchedule, "app/station/record_schedule"},
      {"velocity_profile", velocityProfile, "app/station/velocity_profile (ebba run --profile)"},
      {"generation_grid", generationGrid, "app/generation/behavior_generator"},
      {"generation_scenarios", generationScenarios, "app/generation/scenario_generator"},
      {"experiences_csv", experiencesCsv, "adaptation/experience_csv + validation"},
      {"sogpr_model", sogprModel, "adaptation/sogpr_file"},
      {"performance_model", performanceModel, "adaptation/performance_model_file"},
      {"library_open", libraryOpen, "adaptation/knowledge_base (open + read)"},
  };
  return t;
}

const TargetInfo* findTarget(const std::string& name) {
  for (const auto& t : targets()) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

void runOne(const TargetInfo& t, const std::uint8_t* data, std::size_t size) {
  try {
    t.run(data, size);
  } catch (const InputError&) {
    // The parser's answer to bad input.
  }
}

}  // namespace ebba::fuzz
