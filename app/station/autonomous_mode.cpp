#include "app/station/autonomous_mode.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "core/units.h"

namespace ebba::app {

const std::array<VelocitySourceInfo, 3>& velocitySources() {
  static const std::array<VelocitySourceInfo, 3> table{{
      {VelocitySource::Experience, "experience"},
      {VelocitySource::Eq39, "eq39"},
      {VelocitySource::Hybrid, "hybrid"},
  }};
  return table;
}

const char* toString(VelocitySource v) {
  switch (v) {
    case VelocitySource::Experience:
      return velocitySources()[0].name;
    case VelocitySource::Eq39:
      return velocitySources()[1].name;
    case VelocitySource::Hybrid:
      return velocitySources()[2].name;
  }
  return "?";
}

VelocitySource parseVelocitySource(const std::string& name, const std::string& field) {
  std::string names;
  for (const auto& v : velocitySources()) {
    if (name == v.name) return v.id;
    names += std::string(names.empty() ? "" : ", ") + v.name;
  }
  throw InputError(field + ": unknown velocity source '" + name + "' (one of " + names + ")");
}

void requireConsistentOptions(const AutonomousOptions& o, const std::string& prefix) {
  if (o.model.step_lengths_from_command && o.velocity_source != VelocitySource::Eq39) {
    throw InputError(prefix + "--model-step-lengths command needs --velocity-source eq39, not " +
                     toString(o.velocity_source));
  }
}

namespace {

// Achieved over theoretical velocity, per axis, from what the experiences expect of `b`; 1 where
// either is unknown or the axis is not commanded. Kept within [0.5, 2]: a correction beyond that
// would extrapolate far from anything experienced.
std::array<double, 3> velocityRatio(const control::Behavior& b,
                                    const adaptation::Performance& expected) {
  const control::VelocityCommand theo = control::theoreticalVelocity(b);
  const std::array<double, 3> t{theo.vx, theo.vy, rad2deg(theo.vrot)};  // p stores deg/s
  std::array<double, 3> r{1.0, 1.0, 1.0};
  for (int i = 0; i < 3; ++i) {
    const double e = expected[i];
    if (std::isfinite(e) && std::fabs(t[i]) > 1e-6 && e * t[i] > 0.0) {
      r[i] = std::clamp(e / t[i], 0.5, 2.0);
    }
  }
  return r;
}

}  // namespace

AutonomousMode::AutonomousMode(const Station& station, const adaptation::BehaviorLibrary& library,
                               const AutonomousOptions& options,
                               std::unique_ptr<adaptation::PerformanceModel> model)
    : options_(options),
      config_(library.config()),
      model_(std::move(model)),
      prio_(adaptation::Prioritization::preset("path_following")) {
  if (!isAutonomous(options_.mode)) {
    throw InputError("autonomous mode: '" + std::string(modeName(options_.mode)) +
                     "' is not a configurator");
  }
  requireConsistentOptions(options_);
  if (options_.mode == Mode::CaseBased) {
    adaptation::CaseBasedConfiguratorOptions o;
    o.k = options_.k;
    o.merge = options_.merge;
    if (!options_.context_exponent) {
      options_.context_exponent = library.effectiveContextExponent();
    }
    o.context_exponent = *options_.context_exponent;
    cbr_ = std::make_unique<adaptation::CaseBasedConfigurator>(
        adaptation::CaseBasedConfigurator::fromLibrary(library, options_.setup, o));
  } else {
    adaptation::ExperienceFilter f;
    f.setup = options_.setup;
    f.action = options_.action;
    model_data_ = library.experiences(f);
    if (!model_) {
      adaptation::PerformanceModelOptions po;
      po.sogpr = adaptation::performanceModelSogprOptions(options_.model_posterior);
      model_ = std::make_unique<adaptation::PerformanceModel>(config_, po);
      model_->train(model_data_);
    }
    mbc_ = std::make_unique<adaptation::ModelBasedConfigurator>(*model_, options_.model);
  }
  last_ = station.controller().commandedBehavior();
}

void AutonomousMode::setPrioritization(const adaptation::Prioritization& p) {
  prio_ = p;
  prio_changed_ = true;
}

std::array<int, 4> AutonomousMode::bins(const adaptation::Context& z) const {
  std::array<int, 4> b{};
  for (int i = 0; i < 4; ++i) {
    const auto& l = config_.context_limits[i];
    const double u = (z[i] - l.min) / std::max(1e-12, l.max - l.min);
    b[i] = std::clamp(static_cast<int>(std::floor(u * options_.context_bins)), 0,
                      options_.context_bins - 1);
  }
  return b;
}

void AutonomousMode::onExperience(const adaptation::Experience& in) {
  if (!options_.learn || !enabled_) return;
  adaptation::Experience e = in;
  e.setup = options_.setup;
  e.action = options_.action;
  e.motion_controller =
      config_.motion_controllers.empty() ? "cpg" : config_.motion_controllers[0].name;
  if (cbr_) {
    const auto* cb = cbr_->caseBase(options_.action, e.motion_controller);
    const size_t before = cb ? cb->contextEvaluationCount() : 0;
    if (cbr_->retain(e)) ++learned_;
    cb = cbr_->caseBase(options_.action, e.motion_controller);
    if (cb && cb->contextEvaluationCount() > before) ++new_context_evaluations_;
  } else if (model_ && model_->learn(e)) {
    ++learned_;
    model_data_.push_back(e);
  }
  experiences_changed_ = true;
}

void AutonomousMode::onControl(Station& st) {
  if (!enabled_) return;
  const control::VelocityCommand cmd = st.status().command;
  const adaptation::Context z = st.evaluation().contextAhead().toArray();
  bool zFinite = true;
  for (double v : z) zFinite = zFinite && std::isfinite(v);
  const std::array<int, 4> zb = zFinite ? bins(z) : last_bins_;
  const bool actionChanged =
      cmd.vx != last_command_.vx || cmd.vy != last_command_.vy || cmd.vrot != last_command_.vrot;
  const bool contextChanged = zb != last_bins_;
  if (!(actionChanged || contextChanged || prio_changed_ || experiences_changed_)) return;
  // Optionally keep a behavior until one evaluation cycle of it was stored (5.3.4).
  if (options_.wait_for_evaluation && waiting_ && !actionChanged &&
      st.experiencesEvaluated() <= behavior_evaluated_at_) {
    return;
  }
  last_command_ = cmd;
  last_bins_ = zb;
  prio_changed_ = experiences_changed_ = false;

  adaptation::Performance commanded;
  commanded.fill(std::nan(""));
  commanded[0] = cmd.vx;
  commanded[1] = cmd.vy;
  commanded[2] = rad2deg(cmd.vrot);  // velocity_rot is stored in deg/s
  const adaptation::Context zq = zFinite ? z : adaptation::Context{0, 0, 0, 0};
  Decision d;
  d.time_s = st.time();
  d.commanded = commanded;
  d.z = zq;
  if (cbr_) {
    const adaptation::Inference inf = cbr_->infer(options_.action, commanded, zq, prio_);
    d.behavior = inf.behavior;
    d.expected = inf.expected;
    d.note = inf.note;
    d.is_default = inf.is_default;
    // The ranking this inference used: the winning controller's best cases, its K merged.
    for (const auto& r : cbr_->rank(options_.action, commanded, zq, prio_, ranking_rows_)) {
      if (r.motion_controller != inf.motion_controller) continue;
      for (std::size_t i = 0; i < r.ranking.size(); ++i) {
        const auto& rc = r.ranking[i];
        RankedCaseView row;
        row.case_id = rc.case_index;
        row.s_c = rc.s_c;
        row.s_a = rc.s_a;
        row.s_z = rc.s_z;
        row.counter = r.case_base->evaluation(rc.evaluation).counter;
        row.behavior = r.case_base->at(static_cast<std::size_t>(rc.case_index)).b;
        row.merged = static_cast<int>(i) < inf.k;
        d.ranking.push_back(row);
      }
    }
  } else {
    const adaptation::ConfiguratorResult r = mbc_->solve(options_.action, commanded, zq, prio_.w);
    d.behavior = r.behavior;
    d.expected = r.predicted.mean;
    d.note = r.converged ? "" : "not converged";
  }
  const auto& schema = st.controller().schema();
  switch (options_.velocity_source) {
    case VelocitySource::Experience:
      d.applied = d.behavior;
      break;
    case VelocitySource::Eq39:
      // The Station keeps the step lengths on the command through eq. 3.9, also when the
      // follower changes the command before the next inference.
      st.setBehavior(d.behavior);
      d.applied = st.controller().commandedBehavior();
      break;
    case VelocitySource::Hybrid: {
      d.velocity_ratio = velocityRatio(d.behavior, d.expected);
      const control::VelocityCommand corrected{cmd.vx / d.velocity_ratio[0],
                                               cmd.vy / d.velocity_ratio[1],
                                               cmd.vrot / d.velocity_ratio[2]};
      d.applied = control::behaviorForVelocity(d.behavior, corrected, schema);
      break;
    }
  }
  if (options_.velocity_source != VelocitySource::Eq39) st.controller().setBehavior(d.applied);
  last_ = d.applied;
  decision_ = std::move(d);
  ++inferences_;
  waiting_ = true;
  behavior_evaluated_at_ = st.experiencesEvaluated();
}

}  // namespace ebba::app
