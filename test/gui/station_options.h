// The options of a station window under test: hexapod on flat, standing, operator "tester",
// with a library and a settings file of its own in the temporary directory, both removed
// first, so that every test starts from no library and no saved settings.
#pragma once

#include <filesystem>
#include <string>

#include "app/gui/main_window.h"

// `name` names the files: NAME.ebba and NAME.ini in the temporary directory.
inline ebba::app::StationWindowOptions freshStationOptions(const std::string& name) {
  namespace fs = std::filesystem;
  ebba::app::StationWindowOptions o;
  o.robot = "hexapod";
  o.track = "flat";
  o.speed = 0.0;
  o.library = (fs::temp_directory_path() / (name + ".ebba")).string();
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(o.library + ext);
  o.settings_file = (fs::temp_directory_path() / (name + ".ini")).string();
  fs::remove(o.settings_file);
  o.operator_name = "tester";
  return o;
}
