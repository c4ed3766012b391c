// ExperienceRecorder: stores the Station's experiences in a behavior library (SQLite, one
// transaction per experience, thesis 4.2/4.4.2), tagged with the operator, session, setup and
// knowledge-base label; creates the library from the robot's shipped configuration if needed.
#pragma once

#include <memory>
#include <string>

#include "adaptation/experience.h"
#include "adaptation/knowledge_base.h"

namespace ebba::app {

struct RecorderOptions {
  std::string library;  // library file (created if missing)
  std::string operator_name = "operator";
  std::string session;  // default: a time stamp
  std::string setup = "sim";
  std::string action = "walk";
  std::string motion_controller = "cpg";
  adaptation::Selection selection = adaptation::Selection::Manual;
  std::string label;  // default: the operator name
};

class ExperienceRecorder {
 public:
  ExperienceRecorder(const std::string& robot, const RecorderOptions& options);

  // Stores it with this recorder's tags; returns the experience as stored (with its id).
  adaptation::Experience store(const adaptation::Experience& e);
  long long stored() const { return stored_; }
  adaptation::BehaviorLibrary& library() { return *library_; }
  const adaptation::BehaviorLibrary& library() const { return *library_; }
  const RecorderOptions& options() const { return options_; }
  // Whether the file at options().library is still the one this recorder opened (false once it
  // was moved, deleted or replaced: what it stores would not be found at the path).
  bool stillAtPath() const;

  // Opens `path`, or creates it from the robot's shipped library configuration.
  static adaptation::BehaviorLibrary openOrCreate(const std::string& path,
                                                  const std::string& robot);

 private:
  RecorderOptions options_;
  std::unique_ptr<adaptation::BehaviorLibrary> library_;
  long long stored_ = 0;
  unsigned long long device_ = 0, inode_ = 0;  // the file opened
};

}  // namespace ebba::app
