// Velocity profiles (thesis 7.1, eq. 7.1): a profile file with a value no run can follow is an
// error naming the file, line and field, not a run that divides by zero or waits for a day.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "app/station/velocity_profile.h"
#include "core/input_error.h"

namespace fs = std::filesystem;
using ebba::InputError;
using ebba::app::VelocityProfile;

namespace {

std::string writeProfile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("ebba_profile_" + name + ".yaml");
  std::ofstream(p, std::ios::trunc) << text;
  return p.string();
}

std::string errorOf(const std::string& file) {
  try {
    VelocityProfile::load(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(VelocityProfile, LoadsStepsAndTheirDefaults) {
  const std::string f = writeProfile(
      "good",
      "steps:\n  - {at_s: 0, velocity: [0.05, 0, 0]}\n  - {at_s: 20, velocity: [0.1, 0, 10]}\n");
  const VelocityProfile p = VelocityProfile::load(f);
  ASSERT_EQ(p.steps.size(), 2u);
  EXPECT_DOUBLE_EQ(p.steps[1].at_s, 20.0);
  EXPECT_NEAR(p.steps[1].v.vrot, 10.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.duration_s, 30.0);  // 10 s after the last step
}

TEST(VelocityProfile, OutOfRangeValuesNameTheFieldAndLine) {
  struct Case {
    std::string name, text, expected;
  };
  const std::vector<Case> cases = {
      {"corr0", "correction_m: 0\nsteps:\n  - {at_s: 0, velocity: [0.1, 0, 0]}\n", "correction_m"},
      {"neg_at", "steps:\n  - {at_s: -1, velocity: [0.1, 0, 0]}\n", "at_s"},
      {"fast", "steps:\n  - {at_s: 0, velocity: [0.1, 0, 0]}\n  - {at_s: 5, velocity: [4, 0, 0]}\n",
       ":3:"},
      {"spin", "steps:\n  - {at_s: 0, velocity: [0.1, 0, 900]}\n", "180 deg/s"},
      {"order",
       "steps:\n  - {at_s: 5, velocity: [0.1, 0, 0]}\n  - {at_s: 5, velocity: [0, 0, 0]}\n",
       "times must increase"},
      {"dur", "duration_s: 3\nsteps:\n  - {at_s: 5, velocity: [0.1, 0, 0]}\n", "duration_s"},
  };
  for (const auto& c : cases) {
    const std::string f = writeProfile(c.name, c.text);
    const std::string e = errorOf(f);
    EXPECT_NE(e.find(f), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.name << ": " << e;
  }
}
