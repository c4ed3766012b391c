// A copy of the arm test robot in a directory of its own per test, with its robot.yaml and
// robot.urdf as text to change before loading: the fixture of the bad-robot-input tests.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/input_error.h"
#include "core/robot_description.h"

// The whole text of a file ("" if it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class RobotCopyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* unit = ::testing::UnitTest::GetInstance();
    dir_ = std::filesystem::temp_directory_path() /
           ("ebba_robotcopy_" + std::to_string(unit->random_seed()) + "_" +
            unit->current_test_info()->test_suite_name() + "_" + unit->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    const std::string arm = std::string(EBBA_TEST_DATA_DIR) + "/robots/arm";
    yaml_ = slurp(arm + "/robot.yaml");
    urdf_ = slurp(arm + "/robot.urdf");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes yaml_ and urdf_, loads the robot into desc_ and returns the error ("" if it loads).
  std::string load() {
    std::ofstream(dir_ / "robot.yaml") << yaml_;
    std::ofstream(dir_ / "robot.urdf") << urdf_;
    try {
      desc_ = ebba::loadRobotDescription(dir_.string());
    } catch (const ebba::InputError& e) {
      return e.what();
    }
    return "";
  }

  std::filesystem::path dir_;
  std::string yaml_, urdf_;
  ebba::RobotDescription desc_;
};
