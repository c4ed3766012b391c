// Controller files (README: Controller files): the walking controller's options beyond the
// thesis, as a YAML map by the names the reports' `controller` uses, so that a robot's tuned
// controller is one file that every command, the station and a standard recipe can name.
#pragma once

#include <string>

#include "control/walking_controller.h"
#include "core/yaml_reader.h"

namespace ebba::control {

// Applies the keys `map` gives onto `o`: edr_inhibition (axes | corner), lift_guard_s,
// lift_guard_margin, attitude_gain, gravity_com_rate, each within the range the command lines
// accept (kLiftGuardRange, ...). A node that is not a map, an unknown key, a value that is not a
// number or is out of its range throws InputError naming the file, the line and the field, and
// leaves `o` as it was.
void applyControllerYaml(const YamlNode& map, ControllerOptions& o);

// Loads `file` (InputError naming it when it is missing or not YAML) and applies it onto `o`.
// A bare name that is no file here names a shipped one: `quadruped_rough` or
// `quadruped_rough.yaml` is resources/controllers/quadruped_rough.yaml.
void applyControllerFile(const std::string& file, ControllerOptions& o);
// The file `name` stands for, as applyControllerFile resolves it.
std::string controllerFilePath(const std::string& name);

}  // namespace ebba::control
