// The configurators' command-line options (configurator_options.h).
#include "app/station/configurator_options.h"

#include <cmath>
#include <locale>
#include <map>
#include <sstream>

#include "adaptation/case_base.h"
#include "core/input_error.h"
#include "core/number_text.h"

namespace ebba::app {

namespace {

constexpr int kMinK = 1, kMaxK = 50;
constexpr double kMaxBudgetS = 3600.0, kMaxClearanceM = 0.3;

double numberIn(const std::string& text, double min, double max, const std::string& prefix) {
  const auto v = parseDouble(text);
  if (!v || !std::isfinite(*v)) throw InputError(prefix + "'" + text + "' is not a number");
  if (*v < min || *v > max) {
    throw InputError(prefix + formatDouble(*v) + " is out of range (" + formatDouble(min) + " to " +
                     formatDouble(max) + ")");
  }
  return *v;
}

}  // namespace

const char* modelStepLengthsName(bool from_command) {
  return from_command ? "command" : "searched";
}

bool parseModelStepLengths(const std::string& name, const std::string& field) {
  if (name == modelStepLengthsName(false)) return false;
  if (name == modelStepLengthsName(true)) return true;
  throw InputError(field + ": unknown rule '" + name + "' (one of " + modelStepLengthsName(false) +
                   ", " + modelStepLengthsName(true) + ")");
}

nlohmann::json configuratorJson(const AutonomousOptions& o) {
  return {{"k", o.k},
          {"merge", adaptation::toString(o.merge)},
          {"context_exponent",
           o.context_exponent ? nlohmann::json(*o.context_exponent) : nlohmann::json(nullptr)},
          {"wait_for_evaluation", o.wait_for_evaluation},
          {"velocity_source", toString(o.velocity_source)},
          {"optimizer", adaptation::toString(o.model.optimizer)},
          {"uncertainty", o.model.use_uncertainty},
          {"search_budget_s", o.model.max_seconds},
          {"obstacle_clearance_m", o.model.obstacle_clearance_m >= 0.0
                                       ? nlohmann::json(o.model.obstacle_clearance_m)
                                       : nlohmann::json(nullptr)},
          {"model_step_lengths", modelStepLengthsName(o.model.step_lengths_from_command)},
          {"model_posterior", adaptation::toString(o.model_posterior)}};
}

const std::vector<ConfiguratorOption>& configuratorOptions() {
  static const std::vector<ConfiguratorOption> table = {
      {"k", "K", "Case-based: how many of the best cases eq. 5.7 merges (1 - 50, default 3)."},
      {"context-exponent", "G",
       "Case-based: s_c = s_a s_z^G (1: eq. 5.2; default: the library's, else 1)."},
      {"merge", "RULE",
       "Case-based: merge the k best cases of the best case's gait (same-gait, the default) or "
       "all of them (all)."},
      {"velocity-source", "SOURCE",
       "Autonomous modes: step lengths and turn rate from the experience, from eq. 3.9 (eq39, "
       "the default), or eq. 3.9 corrected by the experience (hybrid)."},
      {"optimizer", "NAME", "Model-based: the search, cmaes (the default) or pso (thesis 6.1)."},
      {"no-uncertainty", nullptr,
       "Model-based: the cost without the uncertainty term (eq. 6.1 instead of eq. 6.5)."},
      {"budget-s", "S",
       "Model-based: each search's wall-clock limit (thesis 7.1: 1 s; 0: the evaluation limit "
       "alone, the same run at every load)."},
      {"obstacle-clearance", "M",
       "Model-based: over a step ahead the foot lift is searched from its height plus M metres "
       "(0 - 0.3, default 0.05)."},
      {"no-obstacle-clearance", nullptr,
       "Model-based: the foot lift's whole range also over a step (the thesis)."},
      {"model-step-lengths", "RULE",
       "Model-based: the search varies the step lengths (searched, the default, thesis 6.1) or "
       "takes eq. 3.9's for the command (command; with --velocity-source eq39)."},
      {"model-posterior", "P",
       "Model-based: the performance model trained from the library, SOGPR's sparse posterior "
       "(sparse, the default) or the thesis' sliding window (targets)."},
  };
  return table;
}

void parseConfiguratorOptions(const ConfiguratorOptionValue& value, const std::string& command,
                              AutonomousOptions& o) {
  const std::string c = command.empty() ? std::string() : command + ": ";
  std::map<std::string, std::optional<std::string>> v;
  for (const ConfiguratorOption& opt : configuratorOptions()) v[opt.name] = value(opt);
  const auto given = [&](const char* name) { return v.at(name).has_value(); };
  const auto text = [&](const char* name) { return *v.at(name); };
  const auto prefix = [&](const char* name) { return c + "option --" + name + ": "; };
  if (given("k")) {
    const auto k = parseInteger(text("k"));
    if (!k) throw InputError(prefix("k") + "'" + text("k") + "' is not an integer");
    if (*k < kMinK || *k > kMaxK) {
      throw InputError(prefix("k") + std::to_string(*k) + " is out of range (" +
                       std::to_string(kMinK) + " to " + std::to_string(kMaxK) + ")");
    }
    o.k = static_cast<int>(*k);
  }
  if (given("context-exponent")) {
    o.context_exponent = numberIn(text("context-exponent"), adaptation::kEq52ContextExponent,
                                  adaptation::kMaxContextExponent, prefix("context-exponent"));
  }
  if (given("merge")) o.merge = adaptation::parseMergeRule(text("merge"), c + "--merge");
  if (given("velocity-source")) {
    o.velocity_source = parseVelocitySource(text("velocity-source"), c + "--velocity-source");
  }
  // The model-based configurator's search (thesis 6.1): the optimizer, and eq. 6.1 (no
  // uncertainty term) instead of eq. 6.5.
  if (given("optimizer")) {
    o.model.optimizer = adaptation::parseOptimizer(text("optimizer"), c + "--optimizer");
  }
  if (given("no-uncertainty")) o.model.use_uncertainty = false;
  // The search's wall-clock limit (thesis 7.1: 1 s). It makes a model-based run depend on the
  // machine's load; 0 leaves only the evaluation limit, and the run is the same at every load.
  if (given("budget-s")) {
    o.model.max_seconds = numberIn(text("budget-s"), 0.0, kMaxBudgetS, prefix("budget-s"));
  }
  // The foot lift over a step ahead (ConfiguratorOptions::obstacle_clearance_m; off: the thesis).
  if (given("obstacle-clearance") && given("no-obstacle-clearance")) {
    throw InputError(c + "--obstacle-clearance and --no-obstacle-clearance exclude each other");
  }
  if (given("obstacle-clearance")) {
    o.model.obstacle_clearance_m =
        numberIn(text("obstacle-clearance"), 0.0, kMaxClearanceM, prefix("obstacle-clearance"));
  }
  if (given("no-obstacle-clearance")) o.model.obstacle_clearance_m = -1.0;
  // The step lengths of the search's candidates: searched (thesis 6.1) or eq. 3.9's.
  if (given("model-step-lengths")) {
    o.model.step_lengths_from_command =
        parseModelStepLengths(text("model-step-lengths"), c + "--model-step-lengths");
  }
  requireConsistentOptions(o, c);
  if (given("model-posterior")) {
    o.model_posterior =
        adaptation::parseSogprPosterior(text("model-posterior"), c + "--model-posterior");
  }
}

std::string configuratorDifferences(const AutonomousOptions& o, bool k_and_merge) {
  const AutonomousOptions d;
  std::ostringstream s;
  s.imbue(std::locale::classic());
  if (k_and_merge && o.k != d.k) s << ", K " << o.k;
  if (k_and_merge && o.merge != d.merge) s << ", merge " << adaptation::toString(o.merge);
  if (o.context_exponent) s << ", context exponent " << *o.context_exponent;
  if (o.velocity_source != d.velocity_source) {
    s << ", velocity source " << toString(o.velocity_source);
  }
  if (o.model.optimizer != d.model.optimizer) {
    s << ", optimizer " << adaptation::toString(o.model.optimizer);
  }
  if (o.model.use_uncertainty != d.model.use_uncertainty) s << ", no uncertainty (eq. 6.1)";
  if (o.model.max_seconds != d.model.max_seconds) {
    s << ", search budget ";
    if (o.model.max_seconds > 0.0) {
      s << o.model.max_seconds << " s";
    } else {
      s << "unlimited (evaluations only)";
    }
  }
  if (o.model.obstacle_clearance_m != d.model.obstacle_clearance_m) {
    s << ", obstacle clearance ";
    if (o.model.obstacle_clearance_m >= 0.0) {
      s << o.model.obstacle_clearance_m << " m";
    } else {
      s << "off";
    }
  }
  if (o.model.step_lengths_from_command != d.model.step_lengths_from_command) {
    s << ", model step lengths " << modelStepLengthsName(o.model.step_lengths_from_command);
  }
  if (o.model_posterior != d.model_posterior) {
    s << ", model posterior " << adaptation::toString(o.model_posterior);
  }
  return s.str();
}

}  // namespace ebba::app
