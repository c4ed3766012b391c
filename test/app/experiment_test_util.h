// What the experiment tests share: the short step track, a small hexapod library recorded on it
// by a scripted operator, a scratch folder and readers of the reports.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "cli_run.h"

namespace experiment_test {

// A fresh folder of the temporary directory for one test.
inline std::filesystem::path scratch(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path d =
      fs::temp_directory_path() / ("ebba_harness_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string l;
  while (std::getline(s, l)) out.push_back(l);
  return out;
}

// The 0.1 m step of drc (test/app/data/tracks/drc_step.yaml).
inline const std::string& stepTrack() {
  static const std::string t =
      std::string(EBBA_TEST_DATA_DIR) + "/../../app/data/tracks/drc_step.yaml";
  return t;
}

// A hexapod library with four behaviors, 7 s each at a constant velocity on the step track:
// whole step cycles of each are evaluated. Returns DIR/lib.ebba.
inline std::string recordLibrary(const std::filesystem::path& dir) {
  const std::string schedule = (dir / "schedule.yaml").string();
  std::ofstream(schedule) << "drive: velocity\nvelocity: [0.05, 0, 0]\nduration_s: 30\nchanges:\n"
                             "  - {at_s: 0, behavior: {t_cycle: 2.0}}\n"
                             "  - {at_s: 7, behavior: {t_cycle: 2.4}}\n"
                             "  - {at_s: 14, behavior: {t_cycle: 2.2, step_length_z: 0.12}}\n"
                             "  - {at_s: 21, behavior: {t_cycle: 1.8}}\n";
  const std::string lib = (dir / "lib.ebba").string();
  const CliResult r = runCli("record --robot hexapod --track " + stepTrack() + " --library " + lib +
                             " --operator tester --schedule " + schedule + " --seed 1");
  EXPECT_EQ(r.status, 0) << r.out;
  return lib;
}

}  // namespace experiment_test
