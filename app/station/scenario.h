// Scenario loading shared by every command: a robot and a track, by name or path, as the
// immutable descriptions a Simulation is built from.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "core/robot_description.h"
#include "sim/robot.h"
#include "sim/track.h"

namespace ebba::app {

struct Scenario {
  std::shared_ptr<const RobotDescription> robot;
  std::shared_ptr<const sim::TrackSpec> track;
};

// Throws InputError for an unknown name or a bad file.
Scenario loadScenario(const std::string& robot, const std::string& track);

// {x, y, z, roll_deg, pitch_deg, yaw_deg} of a base state.
nlohmann::json poseJson(const sim::BaseState& s);

}  // namespace ebba::app
