// Resource lookup: a shipped robot or track by name, or a path given by the user.
// Search order: $EBBA_RESOURCES, then the source tree's resources/ baked in at build time.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ebba {

std::string resourceRoot();
// Whether a file or folder named by a user exists: false as well when the name cannot even be
// looked up (too long, a file used as a folder, no permission), where std::filesystem::exists
// would throw a filesystem_error that names no file and line of the user's input.
bool pathExists(const std::filesystem::path& p);
bool isDirectory(const std::filesystem::path& p);
// A robot folder: a shipped robot's name ("hexapod"), the name of a robot folder loaded earlier
// in this process (see rememberRobotFolder), or a path to a folder holding robot.yaml.
std::string resolveRobotDir(const std::string& nameOrPath);
// Libraries name their robot by its robot.yaml name; a robot of one's own is found by name
// through the folder it was loaded from (loadRobotDescription remembers every folder it loads
// whose name is not a shipped robot's). Thread-safe.
void rememberRobotFolder(const std::string& name, const std::string& dir);
// A track file: a shipped track's name ("drc") or a path to a YAML file.
std::string resolveTrackFile(const std::string& nameOrPath);
std::vector<std::string> shippedRobots();

// Where package:// URIs of URDF meshes are looked up (ROS convention): the folders set with
// setRobotPackagePath (the CLI's --package-path), then those of $ROS_PACKAGE_PATH (':'-separated).
void setRobotPackagePath(const std::vector<std::string>& dirs);
std::vector<std::string> robotPackagePath();
std::vector<std::string> shippedTracks();

}  // namespace ebba
