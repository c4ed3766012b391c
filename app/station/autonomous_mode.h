// AutonomousMode: the behavior configurator drives the Station (thesis 4.3, 5.3): the action
// comes from the trajectory follower or velocity commands, the state context from the smoothed
// region ahead; a new behavior is inferred when the action, the prioritization or the context
// bin changes, or when new experiences arrive; with learning on, the run's experiences are
// retained (case-based) or learned (model-based) while it runs.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "adaptation/case_based_configurator.h"
#include "adaptation/model_based_configurator.h"
#include "adaptation/performance_model.h"
#include "adaptation/prioritization.h"
#include "app/station/station.h"

namespace ebba::app {

enum class ConfiguratorKind { CaseBased, ModelBased };

struct AutonomousOptions {
  ConfiguratorKind kind = ConfiguratorKind::CaseBased;
  std::string setup = "sim";
  std::string action = "walk";
  int k = 3;                         // k-NN merge (eq. 5.7)
  bool learn = false;                // retain / learn the run's experiences
  bool wait_for_evaluation = false;  // adapt only once the running behavior was evaluated (5.3.4)
  // The configurator picks gait and posture for the context; the step lengths and turn rate
  // then follow the command through eq. 3.9, so that the robot goes where it is sent.
  bool velocity_from_eq39 = true;
  int context_bins = 10;
  adaptation::ConfiguratorOptions model;  // model-based solver options
};

class AutonomousMode {
 public:
  // The case base is built from the library's experiences of the setup; the model-based mode
  // takes a trained model (or trains one from the library when `model` is null).
  AutonomousMode(Station& station, const adaptation::BehaviorLibrary& library,
                 const AutonomousOptions& options,
                 std::unique_ptr<adaptation::PerformanceModel> model = nullptr);

  // Off: the configurator stays loaded but does not drive (manual mode).
  void setEnabled(bool on) {
    enabled_ = on;
    prio_changed_ = true;
  }
  bool enabled() const { return enabled_; }
  void setLearning(bool on) { options_.learn = on; }
  // Changeable at run time (from the station thread).
  void setPrioritization(const adaptation::Prioritization& p);
  const adaptation::Prioritization& prioritization() const { return prio_; }

  long long inferences() const { return inferences_; }
  long long newContextEvaluations() const { return new_context_evaluations_; }
  long long learned() const { return learned_; }
  const control::Behavior& lastBehavior() const { return last_; }
  std::string lastNote() const { return note_; }
  const adaptation::CaseBasedConfigurator* caseBased() const { return cbr_.get(); }
  const adaptation::PerformanceModel* model() const { return model_.get(); }

 private:
  void onControl(Station& st);
  void onExperience(Station& st, const adaptation::Experience& e);
  std::array<int, 4> bins(const adaptation::Context& z) const;

  AutonomousOptions options_;
  adaptation::LibraryConfig config_;
  std::unique_ptr<adaptation::CaseBasedConfigurator> cbr_;
  std::unique_ptr<adaptation::PerformanceModel> model_;
  std::unique_ptr<adaptation::ModelBasedConfigurator> mbc_;
  adaptation::Prioritization prio_;
  bool enabled_ = true;
  bool prio_changed_ = true, experiences_changed_ = false;
  control::VelocityCommand last_command_{1e9, 1e9, 1e9};
  std::array<int, 4> last_bins_{-1, -1, -1, -1};
  long long behavior_evaluated_at_ = 0;  // evaluations count when the behavior was applied
  bool waiting_ = false;
  control::Behavior last_;
  std::string note_;
  long long inferences_ = 0, new_context_evaluations_ = 0, learned_ = 0;
};

}  // namespace ebba::app
