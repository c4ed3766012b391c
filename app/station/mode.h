// Mode: who drives the robot — the operator (manual) or a behavior configurator (thesis 4.3:
// case-based, chapter 5; model-based, chapter 6). The one definition of the closed set: its
// names for the command line, its labels for people, parse and to-string next to the enum.
#pragma once

#include <array>
#include <string>

namespace ebba::app {

enum class Mode { Manual, CaseBased, ModelBased };

struct ModeInfo {
  Mode mode;
  const char* name;   // command-line name: manual, cbr, model
  const char* label;  // what the station shows
  bool autonomous;    // a configurator drives
};

// Every mode, in the order the station lists them.
const std::array<ModeInfo, 3>& modes();
// Exhaustive: a new enumerator without its row fails to compile (-Wswitch).
const ModeInfo& info(Mode m);
inline const char* modeName(Mode m) {
  return info(m).name;
}
inline const char* modeLabel(Mode m) {
  return info(m).label;
}
inline bool isAutonomous(Mode m) {
  return info(m).autonomous;
}
// By command-line name; InputError naming `field` and listing the names otherwise.
Mode parseMode(const std::string& name, const std::string& field = "--mode");

}  // namespace ebba::app
