// Shared by the knowledge-base tests: temporary folders and a small sample experience.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "adaptation/experience.h"

namespace ebba::adaptation::test {

// A fresh folder under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "ebba_kb_XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// An experience of the hexapod's walk action with distinct, exactly representable values.
inline Experience sampleExperience(int i, const control::Behavior& base) {
  Experience e;
  e.b = base;
  e.z = {1.5 * i, -0.25, 0.05, 10.0};
  e.p = {0.05, 0.0, 1.0, 0.22, 0.8, 0.1, 30.0, 120.0, 0.9, 0.5};
  e.setup = "sim";
  e.action = "walk";
  e.motion_controller = "cpg";
  e.selection = Selection::Manual;
  e.label = "op1";
  e.operator_name = "op1";
  e.session = "s1";
  e.track = "indoor";
  e.wall_time = "2024-05-01T12:00:00.000Z";
  e.sim_time = 2.0 * (i + 1);
  e.cycle_duration = 2.0;
  return e;
}

}  // namespace ebba::adaptation::test
