// Session: the one owner of the runtime. It owns the Station (simulation, control,
// self-evaluation) and everything wired around it: the experience recorder, the configurators
// (case-based and model-based, thesis chapters 5 and 6), the run scorer (5.3.1), the
// prioritization and the mode. Front ends (the station window, `ebba run`, `ebba record`,
// `ebba walk`, experiments, tests) send typed commands and read one immutable view published per
// view period; none of them wires these parts itself. Qt-free.
//
// Threads: a Session is owned by the station thread, the one that steps its Station (the
// StationRunner's worker in the GUI, the main thread in the CLI). Every member below is touched
// only there, except post() and view(), which any thread may call.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include "adaptation/prioritization.h"
#include "app/station/autonomous_mode.h"
#include "app/station/experience_recorder.h"
#include "app/station/mode.h"
#include "app/station/run_scorer.h"
#include "app/station/scenario.h"
#include "app/station/station.h"

namespace ebba::app {

struct SessionOptions {
  StationOptions station;
  // The behavior library; empty: none (recording and the autonomous modes are refused).
  std::string library;
  // A missing library file is created from the robot's shipped configuration (the station);
  // false: it must exist (`ebba run`).
  bool create_library = true;
  RecorderOptions recorder;      // tags of recorded experiences (its `library` is ignored)
  AutonomousOptions autonomous;  // k, learning, setup, solver; the mode comes from `mode`
  std::string model_file;        // a trained model for the model-based mode (default: trained)
  adaptation::Prioritization prioritization = adaptation::Prioritization::preset("path_following");
  Mode mode = Mode::Manual;
  bool recording = false;
  // Finished runs are stored in the library's run history (with a library).
  bool store_runs = true;
  double view_period_s = 0.1;  // simulated time between published views
  int slice_steps = 30;        // points of the model slice
};

// The commands a front end sends; each applies at the next step boundary.
namespace command {
struct SetBehavior {  // the operator's behavior (manual mode)
  control::Behavior behavior;
};
struct Drive {  // manual driving (eq. 3.9 inverse); ends path following
  control::VelocityCommand velocity;
};
struct Stop {};  // stand still, end path following
struct FollowPath {
  bool on = true;
};
struct ResetToPath {};  // set the robot back to the nearest path point
struct SetMode {
  Mode mode = Mode::Manual;
};
struct SetRecording {
  bool on = true;
};
struct SetLearning {
  bool on = true;
};
struct SetPrioritization {
  adaptation::Prioritization prioritization;
};
struct SetOperator {  // a new operator is a new recording session
  std::string name;
};
struct SetSliceAxes {  // the model slice: behavior parameter and performance feature
  int param = 0;
  int feature = 0;
};
struct NewRun {};  // close the current run (kept if it got anywhere) and score a new one
}  // namespace command

using SessionCommand =
    std::variant<command::SetBehavior, command::Drive, command::Stop, command::FollowPath,
                 command::ResetToPath, command::SetMode, command::SetRecording,
                 command::SetLearning, command::SetPrioritization, command::SetOperator,
                 command::SetSliceAxes, command::NewRun>;

// One scored run: from the start of the session, a mode change or NewRun, to the end of the
// path or the next change.
struct RunRecord {
  std::string started_utc;
  std::string robot, track, operator_name;
  Mode mode = Mode::Manual;
  RunScores scores;
  double duration_s = 0.0;      // simulated
  std::int64_t library_id = 0;  // its row in the library's runs table (0: not stored)
  // The scores along the path (shared: views are copied, traces are not).
  std::shared_ptr<const std::vector<adaptation::RunTracePoint>> trace;
};

// The model-based configurator's prediction along one parameter at the behavior and context of
// its latest decision (thesis fig. 7.3).
struct ModelSliceView {
  int param = -1, feature = 0;
  std::vector<double> x, mean, std;
  // The experiences near the slice: within one lengthscale of the model's kernel in the other
  // inputs (parameters and context, normalized), the nearest kMaxObservations; the parameter's
  // value and the feature's.
  static constexpr std::size_t kMaxObservations = 200;
  std::vector<double> observed_x, observed_y;
};

// What a front end reads: immutable once published.
struct SessionView {
  double time_s = 0.0;
  Mode mode = Mode::Manual;
  std::string robot, track, library, operator_name;
  bool recording = false, learning = false;
  long long recorded = 0;   // experiences this session stored
  RunScores scores;         // the current run
  long long run_index = 0;  // 0 for the first run of the session
  // The library's run history when the session began (shared: it does not change).
  std::shared_ptr<const std::vector<RunRecord>> history;
  std::vector<RunRecord> finished_runs;  // this session's, oldest first
  adaptation::Prioritization prioritization;
  Decision decision;  // the configurator's latest inference (autonomous modes)
  ModelSliceView slice;
  long long inferences = 0, new_context_evaluations = 0;
  std::string error;          // the latest failed command's message
  long long error_count = 0;  // grows with every failure, so each is shown once
};

class Session {
 public:
  // Throws InputError (a bad library, model file or prioritization).
  Session(const Scenario& scenario, const SessionOptions& options);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // --- any thread ---
  // Queues a command for the next step boundary; a failure is reported in the view.
  void post(SessionCommand c);
  // The latest published view (never null).
  std::shared_ptr<const SessionView> view() const;

  // --- the station thread ---
  // Applies a command now; throws InputError if it cannot be carried out.
  void apply(const SessionCommand& c);
  // Publishes the view now (the view period publishes by itself).
  void publishView();

  struct DriveResult {
    bool diverged = false;
    bool path_done = false;
  };
  // The drive loop of the headless front ends: whole control periods until `until_s` of
  // simulated time, the end of the path (if `stop_at_path_end`) or diverged physics.
  // `each_period` runs before every control period: the front end's chance to command.
  DriveResult drive(double until_s, bool stop_at_path_end,
                    const std::function<void(Session&)>& each_period = {});

  Station& station() { return *station_; }
  const Station& station() const { return *station_; }
  Mode mode() const { return mode_; }
  const RunScorer& scorer() const { return *scorer_; }
  // The configurator of the current mode; null in manual mode.
  const AutonomousMode* autonomous() const;
  const ExperienceRecorder* recorder() const { return recorder_.get(); }
  const SessionOptions& options() const { return options_; }
  // Called with every experience as stored (with its id), after it was stored.
  void onStored(std::function<void(const adaptation::Experience&)> f) {
    stored_listeners_.push_back(std::move(f));
  }

 private:
  void onControl();
  void onExperience(const adaptation::Experience& e);
  void setMode(Mode m);
  void setRecording(bool on);
  // Station::setEvaluating from recording, the mode and learning.
  void updateEvaluating();
  void closeRun();
  RunRecord currentRun() const;
  void finishRun(RunRecord r);
  void loadHistory();
  AutonomousMode* active();
  AutonomousMode* configuratorOf(Mode m) const;
  AutonomousMode& configurator(Mode m);
  void computeSlice();
  void sliceObservations(const adaptation::PerformanceModel& model,
                         const std::vector<adaptation::Experience>& experiences, const Decision& d);

  Scenario scenario_;
  SessionOptions options_;
  std::unique_ptr<Station> station_;
  std::vector<Station::ListenerId> listeners_;
  Mode mode_ = Mode::Manual;
  bool recording_ = false;
  std::unique_ptr<ExperienceRecorder> recorder_;
  std::unique_ptr<AutonomousMode> cbr_, model_;
  std::unique_ptr<RunScorer> scorer_;
  std::string run_started_utc_;
  double run_started_s_ = 0.0;
  bool run_reported_ = false;  // the current run's end of path was recorded
  long long run_index_ = 0;
  std::shared_ptr<const std::vector<RunRecord>> history_;
  std::vector<RunRecord> finished_runs_;
  adaptation::Prioritization prio_;
  ModelSliceView slice_;
  double slice_decision_time_ = -2.0;
  std::vector<std::function<void(const adaptation::Experience&)>> stored_listeners_;
  double next_view_s_ = 0.0;
  std::string error_;
  long long error_count_ = 0;

  mutable std::mutex view_mutex_;
  std::shared_ptr<const SessionView> view_;
};

}  // namespace ebba::app
