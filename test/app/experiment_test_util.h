// What the experiment tests share: the short step track and a small hexapod library recorded on
// it by a scripted operator.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "cli_run.h"

namespace experiment_test {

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
