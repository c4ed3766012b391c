// CaseBasedConfigurator: the case-based behavior configurator (thesis chapter 5): one CaseBase per
// action and motion controller of a behavior library's setup; infers the supposedly best behavior.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "adaptation/case_base.h"
#include "adaptation/knowledge_base.h"
#include "adaptation/prioritization.h"

namespace ebba::adaptation {

// Which of the best cases eq. 5.7 merges.
enum class MergeRule {
  // The K best cases whatever their gait: eq. 5.7 as the thesis states it.
  AllGaits,
  // The K best cases of the best case's gait: phase_shift within gait_tolerance of the best
  // case's. EBBA's refinement: the mean of a tripod (phase_shift 0) and a wave gait (1) is a gait
  // nobody experienced, with the centre of mass outside the support polygon in the hexapod's
  // mid-cycle (the 0.17 of a tripod and a climbing gait gave ssm -0.07 m). Cases of the other
  // gaits are left out, so fewer than K may be merged.
  SameGait,
};
const char* toString(MergeRule r);
// "all" or "same-gait"; InputError naming `field` otherwise.
MergeRule parseMergeRule(const std::string& name, const std::string& field);

struct CaseBasedConfiguratorOptions {
  CaseBaseOptions case_base;
  int k = 3;  // eq. 5.7 (thesis 5.3.2: merging the three to five best is advantageous)
  double context_exponent = 1.0;  // CaseQuery::context_exponent
  MergeRule merge = MergeRule::SameGait;
  double gait_tolerance = 0.1;  // phase_shift, of its [0, 1]: the same gait for MergeRule::SameGait
};

// What one motion controller proposes (thesis 4.2: several controllers may realize an action).
struct ControllerEstimate {
  std::string motion_controller;
  std::size_t usable_cases = 0;  // among those ranked: up to k (times 8 for SameGait)
  MergedBehavior merged;         // merged.k == 0: no usable case
  int other_gaits = 0;           // better cases of other gaits left out (MergeRule::SameGait)
};

struct Inference {
  control::Behavior behavior;
  Performance expected{};         // NaN with the defaults
  std::string motion_controller;  // the winner; the action's first one with the defaults
  double s_c = 0.0;               // the winner's best case similarity
  int k = 0;                      // cases merged
  int other_gaits = 0;            // better cases of other gaits left out (MergeRule::SameGait)
  bool is_default = false;        // no usable case: the library's default behavior
  std::string note;               // how the behavior was chosen, for logs and the CLI
  std::vector<ControllerEstimate> controllers;
};

// The ranking of one motion controller's case base (the expert-system view of 5.2).
struct ControllerRanking {
  std::string motion_controller;
  const CaseBase* case_base = nullptr;
  std::vector<RankedCase> ranking;
};

class CaseBasedConfigurator {
 public:
  // From experiences in memory: those of `setup` (setups never mix, 4.2) go to the case base of
  // their action and motion controller; others are ignored. InputError for an unknown setup or
  // an experience of another robot.
  CaseBasedConfigurator(const LibraryConfig& config, const std::string& setup,
                        const std::vector<Experience>& experiences,
                        const CaseBasedConfiguratorOptions& options = {});
  // Built at load time from every knowledge base of the library's setup.
  static CaseBasedConfigurator fromLibrary(const BehaviorLibrary& library, const std::string& setup,
                                           const CaseBasedConfiguratorOptions& options = {});

  // The query of eqs. 5.4 and 5.6: a = targetValues(action, commanded) (commanded features that
  // are NaN are not commanded and take no part), z, and the prioritization's w and w_z.
  CaseQuery query(const std::string& action, const Performance& commanded, const Context& z,
                  const Prioritization& prio) const;
  // Every motion controller of the action: its ranked usable cases (limit > 0: the best only).
  std::vector<ControllerRanking> rank(const std::string& action, const Performance& commanded,
                                      const Context& z, const Prioritization& prio,
                                      std::size_t limit = 0) const;
  // The supposedly best behavior: per motion controller the k-NN merge of its best cases; the
  // higher best-case s_c wins (ties: the action's first controller). Without any usable case the
  // library's default behavior, is_default set.
  Inference infer(const std::string& action, const Performance& commanded, const Context& z,
                  const Prioritization& prio) const;

  // Retain (5.2): an experience of this setup joins its case base; false if it is of another
  // setup, action or controller, or was not stored (CaseBase::retain).
  bool retain(const Experience& e);

  const CaseBase* caseBase(const std::string& action, const std::string& motion_controller) const;
  const LibraryConfig& config() const { return config_; }
  const std::string& setup() const { return setup_; }
  const CaseBasedConfiguratorOptions& options() const { return options_; }

 private:
  CaseBasedConfigurator(const LibraryConfig& config, const std::string& setup,
                        const CaseBasedConfiguratorOptions& options);
  CaseBase* mutableCaseBase(const std::string& action, const std::string& motion_controller);
  const ActionConfig& action(const std::string& name) const;

  LibraryConfig config_;
  std::string setup_;
  CaseBasedConfiguratorOptions options_;
  std::map<std::pair<std::string, std::string>, CaseBase> case_bases_;
};

}  // namespace ebba::adaptation
