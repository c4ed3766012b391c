#include "core/resources.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "core/input_error.h"
#include "core/text.h"

namespace fs = std::filesystem;

namespace ebba {

std::string resourceRoot() {
  if (const char* env = std::getenv("EBBA_RESOURCES"); env && *env) return env;
  return EBBA_RESOURCE_DIR;
}

std::vector<std::string> shippedRobots() {
  std::vector<std::string> names;
  const fs::path dir = fs::path(resourceRoot()) / "robots";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory() && fs::exists(e.path() / "robot.yaml")) {
      names.push_back(e.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

namespace {
std::mutex package_mutex;
std::vector<std::string>& explicitPackagePath() {
  static std::vector<std::string> dirs;
  return dirs;
}
}  // namespace

void setRobotPackagePath(const std::vector<std::string>& dirs) {
  std::lock_guard<std::mutex> lock(package_mutex);
  explicitPackagePath() = dirs;
}

std::vector<std::string> robotPackagePath() {
  std::vector<std::string> dirs;
  {
    std::lock_guard<std::mutex> lock(package_mutex);
    dirs = explicitPackagePath();
  }
  if (const char* env = std::getenv("ROS_PACKAGE_PATH"); env && *env) {
    std::string s = env;
    size_t start = 0;
    while (start <= s.size()) {
      const size_t colon = s.find(':', start);
      const std::string d = s.substr(start, colon == std::string::npos ? colon : colon - start);
      if (!d.empty()) dirs.push_back(d);
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  return dirs;
}

std::vector<std::string> shippedTracks() {
  std::vector<std::string> names;
  const fs::path dir = fs::path(resourceRoot()) / "tracks";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") {
      names.push_back(e.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

namespace {
std::mutex g_remembered_mutex;
std::map<std::string, std::string> g_remembered;  // robot name -> folder
}  // namespace

void rememberRobotFolder(const std::string& name, const std::string& dir) {
  if (name.empty() || fs::exists(fs::path(resourceRoot()) / "robots" / name / "robot.yaml")) return;
  const std::lock_guard<std::mutex> lock(g_remembered_mutex);
  g_remembered[name] = fs::absolute(dir).lexically_normal().string();
}

bool pathExists(const std::filesystem::path& p) {
  std::error_code ec;
  return fs::exists(p, ec) && !ec;
}

bool isDirectory(const std::filesystem::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec) && !ec;
}

std::string resolveRobotDir(const std::string& nameOrPath) {
  if (nameOrPath.empty()) throw InputError("--robot: empty robot name");
  const bool looksLikePath = nameOrPath.find('/') != std::string::npos || nameOrPath[0] == '.';
  if (looksLikePath) {
    const fs::path p(nameOrPath);
    if (isDirectory(p)) {
      if (!pathExists(p / "robot.yaml")) {
        throw InputError(nameOrPath, 0, "robot folder has no robot.yaml");
      }
      return p.string();
    }
    throw InputError(nameOrPath, 0, "no such robot folder");
  }
  const fs::path p = fs::path(resourceRoot()) / "robots" / nameOrPath;
  if (pathExists(p / "robot.yaml")) return p.string();
  {
    const std::lock_guard<std::mutex> lock(g_remembered_mutex);
    const auto it = g_remembered.find(nameOrPath);
    if (it != g_remembered.end()) return it->second;
  }
  throw InputError("unknown robot '" + nameOrPath + "' (shipped: " + joinText(shippedRobots()) +
                   "; or give the path of a robot folder)");
}

std::string resolveTrackFile(const std::string& nameOrPath) {
  if (nameOrPath.empty()) throw InputError("--track: empty track name");
  const bool looksLikePath =
      nameOrPath.find('/') != std::string::npos ||
      (nameOrPath.size() > 5 && nameOrPath.compare(nameOrPath.size() - 5, 5, ".yaml") == 0);
  if (looksLikePath) {
    if (fs::is_regular_file(nameOrPath)) return nameOrPath;
    throw InputError(nameOrPath, 0, "no such track file");
  }
  const fs::path p = fs::path(resourceRoot()) / "tracks" / (nameOrPath + ".yaml");
  if (fs::exists(p)) return p.string();
  throw InputError("unknown track '" + nameOrPath + "' (shipped: " + joinText(shippedTracks()) +
                   "; or give the path of a track YAML file)");
}

}  // namespace ebba
