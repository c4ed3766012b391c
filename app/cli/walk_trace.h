// The trace of `ebba walk --trace` and `ebba run --trace`: one CSV row per control period, what
// a researcher needs to see how and where the robot fell (the base pose, the command, the belly
// and leg-segment contacts, the tip-over flag, each leg's phase and contact).
#pragma once

#include <fstream>
#include <string>

#include "app/station/station.h"

namespace ebba::app {

class WalkTrace {
 public:
  // Opens `path` and writes the header (nothing when empty); InputError naming the path and
  // --trace when it cannot be written.
  explicit WalkTrace(const std::string& path);
  // One row: the station's state after its latest control period.
  void sample(Station& st);
  // Closes the file; InputError when it could not be written in full.
  void close();

 private:
  std::string path_;
  std::ofstream f_;
};

}  // namespace ebba::app
