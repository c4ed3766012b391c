// AutonomousMode: the behavior configurator drives the Station (thesis 4.3, 5.3): the action
// comes from the trajectory follower or velocity commands, the state context from the smoothed
// region ahead; a new behavior is inferred when the action, the prioritization or the context
// bin changes, or when new experiences arrive; with learning on, the run's experiences are
// retained (case-based) or learned (model-based) while it runs. Its owner (the Session) calls
// onControl and onExperience from the station thread; everything here belongs to that thread.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "adaptation/case_based_configurator.h"
#include "adaptation/model_based_configurator.h"
#include "adaptation/performance_model.h"
#include "adaptation/prioritization.h"
#include "app/station/mode.h"
#include "app/station/station.h"

namespace ebba::app {

// Where the step lengths and turn rate of the applied behavior come from. The configurator
// always chooses gait and posture; for the velocity parts:
//   experience  the merged or optimized behavior as it is (the thesis' way, 5.3 and 7.1)
//   eq39        the inverse of eq. 3.9 for the command at the chosen t_cycle and t_shift
//               (model-based with --model-step-lengths command, configurator_options.h: the
//               search predicts each candidate at these)
//   hybrid      eq. 3.9 corrected by the ratio of achieved to theoretical velocity of the
//               experiences the configurator drew on (case-based: the merged cases' mean
//               performance; model-based: the predicted velocity at the chosen behavior)
enum class VelocitySource { Experience, Eq39, Hybrid };
struct VelocitySourceInfo {
  VelocitySource id;
  const char* name;
};
const std::array<VelocitySourceInfo, 3>& velocitySources();
const char* toString(VelocitySource v);
// InputError naming `field` and listing the names for another one.
VelocitySource parseVelocitySource(const std::string& name,
                                   const std::string& field = "--velocity-source");

struct AutonomousOptions {
  Mode mode = Mode::CaseBased;  // an autonomous mode (InputError for Mode::Manual)
  std::string setup = "sim";
  std::string action = "walk";
  int k = 3;  // k-NN merge (eq. 5.7)
  // Case-based: s_c = s_a s_z^exponent (1: eq. 5.2); none: the library's
  // (BehaviorLibrary::contextExponent, written by `ebba kb standard`), else 1.
  std::optional<double> context_exponent;
  // Case-based: which of the best cases eq. 5.7 merges (adaptation::MergeRule).
  adaptation::MergeRule merge = adaptation::MergeRule::SameGait;
  bool learn = false;                // retain / learn the run's experiences
  bool wait_for_evaluation = false;  // adapt only once the running behavior was evaluated (5.3.4)
  VelocitySource velocity_source = VelocitySource::Eq39;
  int context_bins = 10;
  adaptation::ConfiguratorOptions model;  // model-based solver options
  // The performance model trained from the library when none is given: the sparse posterior on
  // every experience (adaptation/sogpr.h; with importance-based replacement) or the thesis' own
  // (eq. 6.3 on the elements' targets, Table 6.1's sliding window);
  // adaptation::performanceModelSogprOptions.
  adaptation::SogprPosterior model_posterior = adaptation::SogprPosterior::Sparse;
};

// The rule between the options: the step lengths of eq. 3.9 in the model-based search
// (model.step_lengths_from_command) are those the eq39 velocity source applies, so they need it.
// InputError beginning with `prefix` otherwise.
void requireConsistentOptions(const AutonomousOptions& o, const std::string& prefix = "");

// One case of the ranking the configurator used (the expert-system view of thesis 5.2).
struct RankedCaseView {
  std::int32_t case_id = -1;
  double s_c = 0.0, s_a = 0.0, s_z = 0.0;
  std::int32_t counter = 0;
  control::Behavior behavior;
  bool merged = false;  // one of the K cases merged into the applied behavior (eq. 5.7)
};

// The configurator's latest inference: its inputs and what it chose.
struct Decision {
  double time_s = -1.0;  // < 0: none yet
  adaptation::Performance commanded{};
  adaptation::Context z{};
  control::Behavior behavior;  // as chosen (before the velocity source sets step lengths)
  control::Behavior applied;   // as applied
  // What the experiences say the chosen behavior achieves (NaN: unknown), and the hybrid
  // source's correction: achieved / theoretical velocity per axis (x, y, rot; 1: none).
  adaptation::Performance expected{};
  std::array<double, 3> velocity_ratio{1.0, 1.0, 1.0};
  std::string note;
  bool is_default = false;
  std::vector<RankedCaseView> ranking;  // case-based: the best cases of the winning controller
};

class AutonomousMode {
 public:
  // The case base is built from the library's experiences of the setup; the model-based mode
  // takes a trained model (or trains one from the library when `model` is null).
  AutonomousMode(const Station& station, const adaptation::BehaviorLibrary& library,
                 const AutonomousOptions& options,
                 std::unique_ptr<adaptation::PerformanceModel> model = nullptr);

  // After every control period: infers and applies a behavior when its inputs changed.
  void onControl(Station& st);
  // For every evaluated step cycle: retain or learn it (with learning on).
  void onExperience(const adaptation::Experience& e);

  // Off: the configurator stays loaded but does not drive (manual mode).
  void setEnabled(bool on) {
    enabled_ = on;
    prio_changed_ = true;
  }
  bool enabled() const { return enabled_; }
  void setLearning(bool on) { options_.learn = on; }
  bool learning() const { return options_.learn; }
  Mode mode() const { return options_.mode; }
  // How many of the ranked cases a Decision keeps (the station shows the best ten).
  void setRankingRows(std::size_t n) { ranking_rows_ = n; }
  // Changeable at run time (from the station thread).
  void setPrioritization(const adaptation::Prioritization& p);
  const adaptation::Prioritization& prioritization() const { return prio_; }

  long long inferences() const { return inferences_; }
  long long newContextEvaluations() const { return new_context_evaluations_; }
  long long learned() const { return learned_; }
  const control::Behavior& lastBehavior() const { return last_; }
  const std::string& lastNote() const { return decision_.note; }
  const Decision& lastDecision() const { return decision_; }
  const adaptation::CaseBasedConfigurator* caseBased() const { return cbr_.get(); }
  const adaptation::PerformanceModel* model() const { return model_.get(); }
  // Model-based: the experiences of the library the model stands on, and those it learned
  // since (the model slice draws the ones near it).
  const std::vector<adaptation::Experience>& modelExperiences() const { return model_data_; }

 private:
  std::array<int, 4> bins(const adaptation::Context& z) const;

  AutonomousOptions options_;
  adaptation::LibraryConfig config_;
  std::unique_ptr<adaptation::CaseBasedConfigurator> cbr_;
  std::unique_ptr<adaptation::PerformanceModel> model_;
  std::unique_ptr<adaptation::ModelBasedConfigurator> mbc_;
  std::vector<adaptation::Experience> model_data_;
  adaptation::Prioritization prio_;
  bool enabled_ = true;
  bool prio_changed_ = true, experiences_changed_ = false;
  control::VelocityCommand last_command_{1e9, 1e9, 1e9};
  std::array<int, 4> last_bins_{-1, -1, -1, -1};
  long long behavior_evaluated_at_ = 0;  // evaluations count when the behavior was applied
  bool waiting_ = false;
  control::Behavior last_;
  Decision decision_;
  std::size_t ranking_rows_ = 10;
  long long inferences_ = 0, new_context_evaluations_ = 0, learned_ = 0;
};

}  // namespace ebba::app
