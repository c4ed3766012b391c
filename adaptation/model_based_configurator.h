// ModelBasedConfigurator: the model-based behavior inference of thesis 6.1 (Figure 6.1): a
// black-box optimizer (CMA-ES or PSO) searches the adaptable parameters for the behavior whose
// predicted performance minimizes c = w^T err(a, p) + u (eq. 6.5) in a given action context.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "adaptation/optimizer.h"
#include "adaptation/performance_model.h"

namespace ebba::adaptation {

// The black-box optimizers of 6.1. The closed set in one place: a new one is an enumerator, its
// row in optimizerTable(), and its case in ModelBasedConfigurator::solve (exhaustive switch).
enum class ConfiguratorOptimizer { Cmaes, Pso };
struct OptimizerInfo {
  ConfiguratorOptimizer id;
  const char* name;  // command-line name
  const char* what;  // one line for the usage text
};
const std::array<OptimizerInfo, 2>& optimizerTable();
// By command-line name; InputError naming `field` and listing the names otherwise.
ConfiguratorOptimizer parseOptimizer(const std::string& name,
                                     const std::string& field = "--optimizer");
// err() of eq. 6.1, feature-wise on limit-normalized values (thesis 6.1: "e.g. absolute error
// or squared error"); squared is the default, as for the context similarity (eq. 5.2).
enum class ErrorFunction { Squared, Absolute };

const char* toString(ConfiguratorOptimizer o);
const char* toString(ErrorFunction e);

struct ConfiguratorOptions {
  ConfiguratorOptimizer optimizer = ConfiguratorOptimizer::Cmaes;
  ErrorFunction error = ErrorFunction::Squared;
  // false: eq. 6.1 (no uncertainty term); true: eq. 6.5.
  bool use_uncertainty = true;
  double uncertainty_weight = 1.0;  // scales u (1: eq. 6.5 as written)
  double max_seconds = 1.0;         // thesis 7.1: "the maximum time ... is limited to 1 s"
  long long max_evaluations = 20000;
  // Convergence, in normalized parameter units (CMA-ES tol_x) and cost units (CMA-ES tol_fun;
  // PSO: no improvement above it for stall_iterations).
  double tol_fun = 1e-9;
  double tol_x = 1e-4;
  int pso_stall_iterations = 40;
  int population = 0;  // CMA-ES lambda / PSO particles; 0: the optimizer's default
  std::uint64_t seed = 1;
  // CMA-ES start mean; empty: the library defaults of the adaptable parameters.
  std::optional<control::Behavior> start;
  // EBBA's addition to 6.1: where the state context reports a step up ahead (obstacle_height
  // > 0, Algorithm 1), step_length_z is searched from that height plus this clearance (m) up to
  // its limit, so that the swing clears the obstacle whatever the model predicts for lower ones
  // (a swing below the edge stalls the robot at it: the walk's cycles there are no experience the
  // model could learn the cost from). Negative: off, the whole range as in the thesis.
  double obstacle_clearance_m = 0.05;
  // EBBA's addition for its eq39 velocity source (app/station/autonomous_mode.h): the commanded
  // velocities' parameters (step_length_x / y, turn_rate for velocity_x / y / rot) are not
  // searched but set per candidate by the inverse of eq. 3.9 at the candidate's t_cycle and
  // shift (control::behaviorForVelocity, clamped to the library's limits), so that the model
  // predicts the behavior the robot is given, not one whose step lengths are then replaced.
  // false: every adaptable parameter is searched (thesis 6.1).
  bool step_lengths_from_command = false;
};

// The three terms of the cost of one candidate (all in normalized units).
struct CostTerms {
  double error = 0;        // w^T err(a, p)
  double uncertainty = 0;  // u (0 without use_uncertainty)
  double total = 0;        // c = error + uncertainty, eq. 6.5
};

struct ConfiguratorResult {
  control::Behavior behavior;  // adaptable parameters optimized, the others at library defaults
  PerformancePrediction predicted;  // p and its std at `behavior` (physical units)
  Performance target{};             // a: commanded values and best limits; NaN: not in the cost
  CostTerms cost;
  long long evaluations = 0;
  StopReason stop = StopReason::None;
  bool converged = false;  // stopped by TolFun / TolX, not by a budget
  double seconds = 0;
};

class ModelBasedConfigurator {
 public:
  // Keeps a reference to the model: it must outlive the configurator.
  explicit ModelBasedConfigurator(const PerformanceModel& model,
                                  const ConfiguratorOptions& options = ConfiguratorOptions());

  // The supposedly best behavior for (a, z, w). `commanded` holds the commanded values of the
  // action's commanded features (NaN: not commanded, left out of the cost); the meta targets
  // come from the library (Maximize: upper limit, Minimize: lower limit); features outside the
  // action never count. w: one non-negative weight per performance feature (the
  // prioritization). Throws InputError for an unknown action or a negative / non-finite weight.
  ConfiguratorResult solve(const std::string& action, const Performance& commanded,
                           const Context& z, const std::array<double, kPerformanceSize>& w) const;

  // The behavior the cost is evaluated at for a candidate `b`: b itself, or with
  // step_lengths_from_command its step lengths and turn rate for the commanded velocities.
  control::Behavior applied(const control::Behavior& b, const Performance& commanded) const;

  // The cost of one behavior (its adaptable parameters, as applied()) for the same inputs.
  CostTerms evaluate(const control::Behavior& b, const std::string& action,
                     const Performance& commanded, const Context& z,
                     const std::array<double, kPerformanceSize>& w) const;

  const ConfiguratorOptions& options() const { return opt_; }
  const PerformanceModel& model() const { return model_; }

 private:
  struct Problem;
  Problem prepare(const std::string& action, const Performance& commanded, const Context& z,
                  const std::array<double, kPerformanceSize>& w) const;

  const PerformanceModel& model_;
  ConfiguratorOptions opt_;
};

}  // namespace ebba::adaptation
