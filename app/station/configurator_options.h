// The configurators' options as the front ends take and name them (ebba run, ebba experiment
// fixed-vs-adaptive and ebba-station): one table and one parser, so that every front end accepts
// the same names, values and ranges and refuses bad ones with the same message, and one naming
// for reports (configuratorJson), summaries and the station's overlay (configuratorDifferences).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/station/autonomous_mode.h"

namespace ebba::app {

// Where the model-based search takes the step lengths and turn rate of its candidates from
// (adaptation::ConfiguratorOptions::step_lengths_from_command):
//   searched  the search varies them as every other adaptable parameter (thesis 6.1); with the
//             eq39 or hybrid velocity source they are replaced once it has chosen
//   command   the inverse of eq. 3.9 for the command at each candidate's t_cycle and shift, so
//             the model predicts the behavior that is applied (the eq39 velocity source only)
const char* modelStepLengthsName(bool from_command);
// true for "command"; InputError naming `field` for anything but the two names.
bool parseModelStepLengths(const std::string& name,
                           const std::string& field = "--model-step-lengths");

// The configurators' options a run depends on, as reports and summaries name them: k, merge,
// context_exponent (null: the library's), wait_for_evaluation, velocity_source, and the
// model-based search's optimizer, uncertainty (eq. 6.5; false: eq. 6.1), search_budget_s,
// obstacle_clearance_m (null: off), model_step_lengths (modelStepLengthsName) and
// model_posterior. Not the mode, learning or the setup.
nlohmann::json configuratorJson(const AutonomousOptions& o);

struct ConfiguratorOption {
  const char* name;        // without the leading "--"
  const char* value_name;  // nullptr: a flag
  const char* help;        // one sentence, for a --help listing
};
// In the order the usage texts list them: --k, --context-exponent, --merge, --velocity-source,
// --optimizer, --no-uncertainty, --budget-s, --obstacle-clearance, --no-obstacle-clearance,
// --model-step-lengths, --model-posterior.
const std::vector<ConfiguratorOption>& configuratorOptions();

// The value of one option on a command line: nullopt when not given, "" for a flag given.
using ConfiguratorOptionValue =
    std::function<std::optional<std::string>(const ConfiguratorOption&)>;

// Sets the options `value` reports given on top of `o`. A bad value, a value out of its range or
// two options that exclude each other are an InputError beginning with `command` (when not empty)
// and naming the option (e.g. "run: option --k: 0 is out of range (1 to 50)").
void parseConfiguratorOptions(const ConfiguratorOptionValue& value, const std::string& command,
                              AutonomousOptions& o);

// The options of `o` that are not ebba run's defaults, in words for a header line or the
// station's overlay: ", velocity source hybrid, optimizer pso, ..." ("" when every one is the
// default). K and the merge rule lead it with `k_and_merge` (the experiment's summary names them
// always, on their own).
std::string configuratorDifferences(const AutonomousOptions& o, bool k_and_merge = false);

}  // namespace ebba::app
