// ModelBasedConfigurator (model_based_configurator.h): the cost of eq. 6.5 and the optimization
// loop of Figure 6.1.
//
// The cost, on limit-normalized values (thesis 6.1: "normalized between [0, 1] according to
// robot and application-specific limits"): with a_f the normalized target of feature f, mu_f the
// normalized prediction (eq. 6.3), sigma^2 the normalized prediction variance (eq. 6.4; one
// kernel, so the same for every feature) and w'_f = w_f for the features that have a target
// (0 otherwise),
//   squared error:  c = sum_f w'_f (mu_f - a_f)^2 + k_u sum_f w'_f sigma^2
//   absolute error: c = sum_f w'_f |mu_f - a_f|  + k_u sum_f w'_f sigma
// i.e. eq. 6.5 with the uncertainty vector u (one u_f per feature) weighted like the errors, so
// that u is in the unit of err: for the squared error, c is then exactly the expected weighted
// squared error under the GP posterior, E[(p_f - a_f)^2] = (mu_f - a_f)^2 + sigma^2. k_u is
// ConfiguratorOptions::uncertainty_weight (1), 0 when use_uncertainty is off (eq. 6.1).
#include "adaptation/model_based_configurator.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "adaptation/cmaes.h"
#include "adaptation/pso.h"
#include "control/velocity_helper.h"
#include "core/input_error.h"
#include "core/units.h"

namespace ebba::adaptation {

const std::array<OptimizerInfo, 2>& optimizerTable() {
  static const std::array<OptimizerInfo, 2> table{{
      {ConfiguratorOptimizer::Cmaes, "cmaes", "CMA-ES (thesis 6.1, the default)"},
      {ConfiguratorOptimizer::Pso, "pso", "particle swarm optimization (thesis 6.1)"},
  }};
  return table;
}

const char* toString(ConfiguratorOptimizer o) {
  switch (o) {
    case ConfiguratorOptimizer::Cmaes:
      return optimizerTable()[0].name;
    case ConfiguratorOptimizer::Pso:
      return optimizerTable()[1].name;
  }
  return "?";
}

ConfiguratorOptimizer parseOptimizer(const std::string& name, const std::string& field) {
  std::string names;
  for (const OptimizerInfo& o : optimizerTable()) {
    if (name == o.name) return o.id;
    names += std::string(names.empty() ? "" : ", ") + o.name;
  }
  throw InputError(field + ": unknown optimizer '" + name + "' (one of " + names + ")");
}

const char* toString(ErrorFunction e) {
  return e == ErrorFunction::Squared ? "squared" : "absolute";
}

struct ModelBasedConfigurator::Problem {
  Performance target{};   // physical, NaN outside the cost
  Eigen::VectorXd t;      // normalized target (0 where not in the cost)
  Eigen::VectorXd w;      // effective weights w'
  double weight_sum = 0;  // sum of w'
  Eigen::VectorXd x;      // model input: adaptable part filled per candidate, then context
  Eigen::VectorXd mean;   // prediction buffer
  int nb = 0;
  // A whole generation: the model inputs (columns), their means and variances.
  Eigen::MatrixXd xs, means;
  Eigen::VectorXd variances;
};

ModelBasedConfigurator::ModelBasedConfigurator(const PerformanceModel& model,
                                               const ConfiguratorOptions& options)
    : model_(model), opt_(options) {}

ModelBasedConfigurator::Problem ModelBasedConfigurator::prepare(
    const std::string& action, const Performance& commanded, const Context& z,
    const std::array<double, kPerformanceSize>& w) const {
  const LibraryConfig& c = model_.config();
  Problem p;
  p.target = c.targetValues(action, commanded);  // InputError for an unknown action
  p.t = Eigen::VectorXd::Zero(kPerformanceSize);
  p.w = Eigen::VectorXd::Zero(kPerformanceSize);
  for (int f = 0; f < kPerformanceSize; ++f) {
    if (!std::isfinite(w[f]) || w[f] < 0) {
      throw InputError("prioritization: the weight of " + std::string(performanceInfo()[f].name) +
                       " must be finite and >= 0, not " + std::to_string(w[f]));
    }
    if (!std::isfinite(p.target[f])) continue;  // not commanded or not part of the action
    p.t(f) = c.normalizePerformance(f, p.target[f]);
    p.w(f) = w[f];
    p.weight_sum += w[f];
  }
  p.nb = static_cast<int>(model_.adaptable().size());
  p.x = model_.input(c.behavior.defaults(), z);
  p.mean.resize(kPerformanceSize);
  return p;
}

namespace {

// Eq. 6.5 of one prediction (normalized mean and variance).
template <typename Mean>
CostTerms costFrom(const ConfiguratorOptions& o, const Eigen::VectorXd& t, const Eigen::VectorXd& w,
                   double weight_sum, const Mean& mean, double var) {
  CostTerms c;
  if (o.error == ErrorFunction::Squared) {
    c.error = w.dot((mean - t).cwiseAbs2());
    if (o.use_uncertainty) c.uncertainty = o.uncertainty_weight * weight_sum * var;
  } else {
    c.error = w.dot((mean - t).cwiseAbs());
    if (o.use_uncertainty) c.uncertainty = o.uncertainty_weight * weight_sum * std::sqrt(var);
  }
  c.total = c.error + c.uncertainty;
  return c;
}

// Eq. 6.5 for the prepared problem; x already holds the candidate.
CostTerms costOf(const PerformanceModel& model, const ConfiguratorOptions& o,
                 const Eigen::VectorXd& t, const Eigen::VectorXd& w, double weight_sum,
                 const Eigen::VectorXd& x, Eigen::VectorXd& mean) {
  double var = 0;
  model.predictNormalized(x, mean, &var);
  return costFrom(o, t, w, weight_sum, mean, var);
}

// The parameters the inverse of eq. 3.9 sets, with the commanded feature each follows.
struct VelocityParam {
  int feature;
  control::Param param;
};
constexpr std::array<VelocityParam, 3> kVelocityParams{{
    {static_cast<int>(PerformanceFeature::velocity_x), control::Param::step_length_x},
    {static_cast<int>(PerformanceFeature::velocity_y), control::Param::step_length_y},
    {static_cast<int>(PerformanceFeature::velocity_rot), control::Param::turn_rate},
}};

// With step_lengths_from_command, the parameter eq. 3.9 sets for a commanded velocity.
bool fromCommand(const ConfiguratorOptions& o, int param, const Performance& commanded) {
  if (!o.step_lengths_from_command) return false;
  for (const VelocityParam& v : kVelocityParams) {
    if (param == static_cast<int>(v.param)) return std::isfinite(commanded[v.feature]);
  }
  return false;
}

}  // namespace

control::Behavior ModelBasedConfigurator::applied(const control::Behavior& b,
                                                  const Performance& commanded) const {
  if (!opt_.step_lengths_from_command) return b;
  const auto value = [&](int f, double scale) {
    return std::isfinite(commanded[f]) ? commanded[f] * scale : 0.0;
  };
  // velocity_rot is in deg/s, the command's turn rate in rad/s.
  const control::VelocityCommand cmd{value(kVelocityParams[0].feature, 1.0),
                                     value(kVelocityParams[1].feature, 1.0),
                                     value(kVelocityParams[2].feature, deg2rad(1.0))};
  control::Behavior out = control::behaviorForVelocity(b, cmd, model_.config().behavior);
  for (const VelocityParam& v : kVelocityParams) {
    if (!fromCommand(opt_, static_cast<int>(v.param), commanded)) out[v.param] = b[v.param];
  }
  return out;
}

CostTerms ModelBasedConfigurator::evaluate(const control::Behavior& b, const std::string& action,
                                           const Performance& commanded, const Context& z,
                                           const std::array<double, kPerformanceSize>& w) const {
  Problem p = prepare(action, commanded, z, w);
  p.x = model_.input(applied(b, commanded), z);
  return costOf(model_, opt_, p.t, p.w, p.weight_sum, p.x, p.mean);
}

ConfiguratorResult ModelBasedConfigurator::solve(
    const std::string& action, const Performance& commanded, const Context& z,
    const std::array<double, kPerformanceSize>& w) const {
  Problem p = prepare(action, commanded, z, w);
  const int nb = p.nb;
  const std::vector<int>& idx = model_.adaptable();
  const LibraryConfig& c = model_.config();

  // The searched inputs: positions in idx (all of them, or without the parameters that
  // step_lengths_from_command derives from the command).
  std::vector<int> searched;
  for (int k = 0; k < nb; ++k) {
    if (!fromCommand(opt_, idx[k], commanded)) searched.push_back(k);
  }
  const int ns = static_cast<int>(searched.size());
  const bool derived = ns < nb;

  Box box;
  box.lower = Eigen::VectorXd::Zero(ns);
  box.upper = Eigen::VectorXd::Ones(ns);
  OptimizerBudget budget;
  budget.max_evaluations = opt_.max_evaluations;
  budget.max_seconds = opt_.max_seconds;

  const control::Behavior start = opt_.start ? *opt_.start : c.behavior.defaults();
  Eigen::VectorXd x0(ns);
  for (int j = 0; j < ns; ++j) {
    const int i = idx[searched[j]];
    x0(j) = std::min(1.0, std::max(0.0, model_.normalizeParam(i, start[i])));
  }
  // A step up ahead: the foot lift clears it (ConfiguratorOptions::obstacle_clearance_m).
  // (The optimizers need a box of some width: beyond the limit the lift is set to it below.)
  const int lift = static_cast<int>(control::Param::step_length_z);
  const double obstacle = z[static_cast<int>(ContextFeature::obstacle_height)];
  const bool clear = opt_.obstacle_clearance_m >= 0.0 && std::isfinite(obstacle) &&
                     obstacle > 0.0 && c.adaptable[lift];
  const double min_lift = clear ? obstacle + opt_.obstacle_clearance_m : 0.0;
  if (clear) {
    for (int j = 0; j < ns; ++j) {
      if (idx[searched[j]] != lift) continue;
      box.lower(j) = std::min(1.0 - 1e-6, std::max(0.0, model_.normalizeParam(lift, min_lift)));
      x0(j) = std::max(x0(j), box.lower(j));
    }
  }

  // A candidate's behavior: the defaults, its searched parameters, then the derived ones.
  control::Behavior cand = c.behavior.defaults();
  const auto behaviorOf = [&](const Eigen::VectorXd& xs) {
    for (int j = 0; j < ns; ++j)
      cand[idx[searched[j]]] = model_.denormalizeParam(idx[searched[j]], xs(j));
    return applied(cand, commanded);
  };

  std::unique_ptr<AskTellOptimizer> opt;
  StopReason why = StopReason::None;
  if (ns > 0) {
    switch (opt_.optimizer) {
      case ConfiguratorOptimizer::Cmaes: {
        CmaesOptions co;
        co.x0 = x0;
        co.sigma0 = 0.3;
        co.population = opt_.population;
        co.tol_fun = opt_.tol_fun;
        co.tol_x = opt_.tol_x;
        co.seed = opt_.seed;
        opt = std::make_unique<Cmaes>(ns, co, box, budget);
        break;
      }
      case ConfiguratorOptimizer::Pso: {
        PsoOptions po;
        po.particles = opt_.population;
        po.stall_iterations = opt_.pso_stall_iterations;
        po.stall_tolerance = opt_.tol_fun;
        po.seed = opt_.seed;
        opt = std::make_unique<Pso>(ns, po, box, budget);
        break;
      }
    }

    // A generation (swarm) at a time: one batched prediction for all its candidates.
    why = opt->minimizeBatch([&](const std::vector<Eigen::VectorXd>& xbs, std::vector<double>& f) {
      const Eigen::Index n = static_cast<Eigen::Index>(xbs.size());
      if (p.xs.cols() != n) {
        p.xs = p.x.replicate(1, n);  // the context rows stay as prepared
        p.means.resize(kPerformanceSize, n);
        p.variances.resize(n);
      }
      for (Eigen::Index j = 0; j < n; ++j) {
        if (derived) {
          const control::Behavior b = behaviorOf(xbs[j]);
          for (int k = 0; k < nb; ++k) p.xs(k, j) = model_.normalizeParam(idx[k], b[idx[k]]);
        } else {
          for (int k = 0; k < ns; ++k) p.xs(searched[k], j) = xbs[j](k);
        }
      }
      model_.predictNormalizedBatch(p.xs, p.means, p.variances);
      for (Eigen::Index j = 0; j < n; ++j)
        f[j] = costFrom(opt_, p.t, p.w, p.weight_sum, p.means.col(j), p.variances(j)).total;
    });
  }

  ConfiguratorResult r;
  r.behavior = behaviorOf(opt ? opt->best() : Eigen::VectorXd(0));
  if (clear) r.behavior[lift] = std::max(r.behavior[lift], min_lift);
  // Exactly the limits, in spite of rounding in denormalize.
  r.behavior = c.behavior.clamp(r.behavior);
  p.x = model_.input(r.behavior, z);
  r.cost = costOf(model_, opt_, p.t, p.w, p.weight_sum, p.x, p.mean);
  double var = 0;
  model_.predictNormalized(p.x, p.mean, &var);
  r.predicted = model_.denormalize(p.mean, var);
  r.target = p.target;
  r.evaluations = opt ? opt->evaluations() : 0;
  r.stop = why;
  r.converged = !opt || why == StopReason::TolFun || why == StopReason::TolX;
  r.seconds = opt ? opt->elapsedSeconds() : 0.0;
  return r;
}

}  // namespace ebba::adaptation
