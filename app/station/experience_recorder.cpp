#include "app/station/experience_recorder.h"

#include <sys/stat.h>

#include <cctype>
#include <filesystem>

#include "adaptation/library_config.h"

namespace ebba::app {

adaptation::BehaviorLibrary ExperienceRecorder::openOrCreate(const std::string& path,
                                                             const std::string& robot) {
  if (std::filesystem::exists(path)) return adaptation::BehaviorLibrary::open(path, robot);
  const std::string config = adaptation::LibraryConfig::fileFor(robot);
  return adaptation::BehaviorLibrary::create(path, adaptation::LibraryConfig::loadFile(config),
                                             config);
}

ExperienceRecorder::ExperienceRecorder(const std::string& robot, const RecorderOptions& options)
    : options_(options) {
  if (options_.session.empty()) {
    options_.session = adaptation::isoUtcNow();
  }
  if (options_.label.empty()) {
    for (char c : options_.operator_name) {
      options_.label += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    }
  }
  library_ = std::make_unique<adaptation::BehaviorLibrary>(openOrCreate(options_.library, robot));
  struct stat st {};
  if (::stat(options_.library.c_str(), &st) == 0) {
    device_ = st.st_dev;
    inode_ = st.st_ino;
  }
}

bool ExperienceRecorder::stillAtPath() const {
  struct stat st {};
  return ::stat(options_.library.c_str(), &st) == 0 && st.st_dev == device_ && st.st_ino == inode_;
}

adaptation::Experience ExperienceRecorder::store(const adaptation::Experience& in) {
  adaptation::Experience e = in;
  e.setup = options_.setup;
  e.action = options_.action;
  e.motion_controller = options_.motion_controller;
  e.selection = options_.selection;
  e.label = options_.label;
  e.operator_name = options_.operator_name;
  e.session = options_.session;
  e.id = library_->store(e);
  ++stored_;
  return e;
}

}  // namespace ebba::app
