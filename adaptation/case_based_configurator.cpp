#include "adaptation/case_based_configurator.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/input_error.h"
#include "core/text.h"

namespace ebba::adaptation {

const char* toString(MergeRule r) {
  return r == MergeRule::AllGaits ? "all" : "same-gait";
}

MergeRule parseMergeRule(const std::string& name, const std::string& field) {
  if (name == "all") return MergeRule::AllGaits;
  if (name == "same-gait") return MergeRule::SameGait;
  throw InputError(field + ": unknown merge rule '" + name + "' (one of all, same-gait)");
}

namespace {

// How many more than K cases MergeRule::SameGait ranks to find K of the best case's gait.
constexpr std::size_t kGaitSearchFactor = 8;

// The ranking's first K cases of the gait of its first (MergeRule::SameGait), and how many
// better cases of other gaits were passed over on the way.
std::vector<RankedCase> sameGait(const CaseBase& cb, const std::vector<RankedCase>& ranking, int K,
                                 double tolerance, int* other_gaits) {
  std::vector<RankedCase> out;
  *other_gaits = 0;
  if (ranking.empty()) return out;
  constexpr auto kPhase = static_cast<std::size_t>(control::Param::phase_shift);
  const double gait = cb.at(ranking.front().case_index).b[kPhase];
  for (const RankedCase& r : ranking) {
    if (static_cast<int>(out.size()) >= K) break;
    if (std::fabs(cb.at(r.case_index).b[kPhase] - gait) <= tolerance) {
      out.push_back(r);
    } else {
      ++*other_gaits;
    }
  }
  return out;
}

}  // namespace

CaseBasedConfigurator::CaseBasedConfigurator(const LibraryConfig& config, const std::string& setup,
                                             const CaseBasedConfiguratorOptions& options)
    : config_(config), setup_(setup), options_(options) {
  if (!config_.findSetup(setup_)) {
    std::vector<std::string> names;
    for (const auto& s : config_.setups) names.push_back(s.name);
    throw InputError("case-based configurator: unknown setup '" + setup_ +
                     "' (the library declares " + joinText(names) + ")");
  }
  if (options_.k < 1) throw InputError("case-based configurator: k must be >= 1");
  if (!(options_.gait_tolerance >= 0.0 && options_.gait_tolerance <= 1.0)) {
    throw InputError("case-based configurator: the gait tolerance must be within [0, 1], not " +
                     std::to_string(options_.gait_tolerance));
  }
  for (const auto& a : config_.actions) {
    for (const auto& mc : a.motion_controllers) {
      case_bases_.emplace(std::make_pair(a.name, mc), CaseBase(config_, options_.case_base));
    }
  }
}

CaseBasedConfigurator::CaseBasedConfigurator(const LibraryConfig& config, const std::string& setup,
                                             const std::vector<Experience>& experiences,
                                             const CaseBasedConfiguratorOptions& options)
    : CaseBasedConfigurator(config, setup, options) {
  for (auto& [key, cb] : case_bases_) cb.reserve(experiences.size() / 2 + 16, experiences.size());
  for (const auto& e : experiences) {
    if (!e.robot.empty() && e.robot != config_.robot) {
      throw InputError("case-based configurator: an experience of robot '" + e.robot +
                       "' in a library of robot '" + config_.robot + "'");
    }
    retain(e);
  }
}

CaseBasedConfigurator CaseBasedConfigurator::fromLibrary(
    const BehaviorLibrary& library, const std::string& setup,
    const CaseBasedConfiguratorOptions& options) {
  CaseBasedConfigurator c(library.config(), setup, options);
  for (auto& [key, cb] : c.case_bases_) {
    ExperienceFilter f;
    f.setup = setup;
    f.action = key.first;
    f.motion_controller = key.second;
    const auto es = library.experiences(f);
    cb = CaseBase::build(c.config_, es, options.case_base);
  }
  return c;
}

const ActionConfig& CaseBasedConfigurator::action(const std::string& name) const {
  const ActionConfig* a = config_.findAction(name);
  if (!a) {
    std::vector<std::string> names;
    for (const auto& x : config_.actions) names.push_back(x.name);
    throw InputError("case-based configurator: unknown action '" + name +
                     "' (the library declares " + joinText(names) + ")");
  }
  return *a;
}

const CaseBase* CaseBasedConfigurator::caseBase(const std::string& action,
                                                const std::string& motion_controller) const {
  const auto it = case_bases_.find({action, motion_controller});
  return it == case_bases_.end() ? nullptr : &it->second;
}

CaseBase* CaseBasedConfigurator::mutableCaseBase(const std::string& action,
                                                 const std::string& motion_controller) {
  const auto it = case_bases_.find({action, motion_controller});
  return it == case_bases_.end() ? nullptr : &it->second;
}

bool CaseBasedConfigurator::retain(const Experience& e) {
  if (e.setup != setup_) return false;
  CaseBase* cb = mutableCaseBase(e.action, e.motion_controller);
  return cb && cb->retain(e);
}

CaseQuery CaseBasedConfigurator::query(const std::string& action_name, const Performance& commanded,
                                       const Context& z, const Prioritization& prio) const {
  action(action_name);
  prio.validate();
  CaseQuery q;
  q.a = config_.targetValues(action_name, commanded);
  q.z = z;
  q.w = prio.w;
  q.w_z = prio.w_z;
  q.context_exponent = options_.context_exponent;
  return q;
}

std::vector<ControllerRanking> CaseBasedConfigurator::rank(const std::string& action_name,
                                                           const Performance& commanded,
                                                           const Context& z,
                                                           const Prioritization& prio,
                                                           std::size_t limit) const {
  const CaseQuery q = query(action_name, commanded, z, prio);
  std::vector<ControllerRanking> out;
  for (const auto& mc : action(action_name).motion_controllers) {
    const CaseBase* cb = caseBase(action_name, mc);
    out.push_back({mc, cb, cb->rank(q, limit)});
  }
  return out;
}

Inference CaseBasedConfigurator::infer(const std::string& action_name, const Performance& commanded,
                                       const Context& z, const Prioritization& prio) const {
  const CaseQuery q = query(action_name, commanded, z, prio);
  const ActionConfig& a = action(action_name);
  Inference inf;
  int winner = -1;
  for (const auto& mc : a.motion_controllers) {
    const CaseBase* cb = caseBase(action_name, mc);
    // Eq. 5.7 needs only the K best: a partial sort (of more for the same gait's K best).
    const bool same_gait = options_.merge == MergeRule::SameGait;
    const auto k = static_cast<std::size_t>(options_.k);
    auto ranking = cb->rank(q, same_gait ? k * kGaitSearchFactor : k);
    ControllerEstimate est;
    est.motion_controller = mc;
    est.usable_cases = ranking.size();
    if (same_gait)
      ranking = sameGait(*cb, ranking, options_.k, options_.gait_tolerance, &est.other_gaits);
    est.merged = cb->merge(ranking, options_.k);
    inf.controllers.push_back(est);
    const int i = static_cast<int>(inf.controllers.size()) - 1;
    if (est.merged.k > 0 && (winner < 0 || est.merged.s_c > inf.controllers[winner].merged.s_c)) {
      winner = i;
    }
  }
  if (winner < 0) {
    inf.behavior = config_.behavior.defaults();
    inf.expected.fill(std::numeric_limits<double>::quiet_NaN());
    inf.motion_controller = a.motion_controllers.empty() ? "" : a.motion_controllers.front();
    inf.is_default = true;
    inf.note = "no usable case for action '" + action_name + "' in setup '" + setup_ +
               "': the library's default behavior";
    return inf;
  }
  const ControllerEstimate& w = inf.controllers[winner];
  inf.behavior = w.merged.b;
  inf.expected = w.merged.expected;
  inf.motion_controller = w.motion_controller;
  inf.s_c = w.merged.s_c;
  inf.k = w.merged.k;
  inf.other_gaits = w.other_gaits;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "k-NN merge of %d case(s) of motion controller '%s' (best s_c %.4f)", w.merged.k,
                w.motion_controller.c_str(), w.merged.s_c);
  inf.note = buf;
  if (inf.other_gaits > 0)
    inf.note += ", " + std::to_string(inf.other_gaits) + " better case(s) of other gaits left out";
  if (inf.controllers.size() > 1)
    inf.note +=
        ", the best estimate of " + std::to_string(inf.controllers.size()) + " motion controllers";
  return inf;
}

}  // namespace ebba::adaptation
