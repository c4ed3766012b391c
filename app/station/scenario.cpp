#include "app/station/scenario.h"

#include <cmath>

#include "core/resources.h"
#include "core/units.h"

namespace ebba::app {

Scenario loadScenario(const std::string& robot, const std::string& track) {
  Scenario s;
  s.robot = std::make_shared<const RobotDescription>(loadRobotDescription(resolveRobotDir(robot)));
  s.track = std::make_shared<const sim::TrackSpec>(sim::loadTrack(resolveTrackFile(track)));
  return s;
}

nlohmann::json poseJson(const sim::BaseState& s) {
  const Eigen::Vector3d rpy = s.rpy() * rad2deg(1.0);
  return {{"x", s.position.x()}, {"y", s.position.y()},  {"z", s.position.z()},
          {"roll_deg", rpy.x()}, {"pitch_deg", rpy.y()}, {"yaw_deg", rpy.z()}};
}

}  // namespace ebba::app
