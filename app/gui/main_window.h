// MainWindow: the operator station, a front end over a Session. The 3D view in the centre;
// docks for the behavior panel and driving, run control, prioritization, score board,
// knowledge base and telemetry. It renders the Station's latest snapshot and the Session's
// published view, and turns what the user does into Session commands; the simulation runs in
// the StationRunner's worker thread and the GUI never waits for it. It computes nothing the
// Session computes. Layout, robot, track and operator persist (QSettings).
#pragma once

#include <QMainWindow>
#include <QSettings>
#include <QTimer>
#include <memory>
#include <mutex>

#include "app/station/session.h"
#include "app/station/station_runner.h"
#include "widgets/score_board.h"

namespace ebba::widgets {
class SceneView;
class BehaviorPanel;
class PrioritizationPanel;
class TelemetryPanel;
class KnowledgePanel;
class RunControl;
class DriveControl;
}  // namespace ebba::widgets

namespace ebba::app {

struct StationWindowOptions {
  std::string robot = "hexapod";
  std::string track = "flat";
  std::string library;  // behavior library file (default: ebba-<robot>.ebba in the data folder)
  std::string operator_name;
  bool gl = true;
  double speed = 1.0;  // 0 = as fast as possible
  VelocitySource velocity_source = AutonomousOptions{}.velocity_source;
  std::string settings_file;  // QSettings file (tests); empty: the user's settings
};

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(const StationWindowOptions& options, QWidget* parent = nullptr);
  ~MainWindow() override;

  Session& session() { return *session_; }
  Station& station() { return session_->station(); }
  StationRunner& runner() { return *runner_; }
  widgets::SceneView* sceneView() const { return view_; }
  widgets::BehaviorPanel* behaviorPanel() const { return behavior_; }
  widgets::PrioritizationPanel* prioritizationPanel() const { return prio_; }
  widgets::ScoreBoard* scoreBoard() const { return scores_; }
  widgets::KnowledgePanel* knowledgePanel() const { return knowledge_; }
  widgets::RunControl* runControl() const { return run_; }
  const std::string& libraryPath() const { return library_path_; }

  // From the Session's latest view (thread-safe).
  long long experiencesRecorded() const;
  std::string modeName() const;  // the mode's label
  std::array<double, 10> configuratorWeights() const;

  // User actions, posted to the Session.
  void setRecording(bool on);
  void setMode(Mode mode);

 signals:
  // Emitted from the GUI thread after each refresh with the simulated time shown.
  void refreshed(double sim_time);

 private slots:
  void refresh();
  void refreshPanels();

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  void buildDocks();
  void keyPressEvent(QKeyEvent* e) override;
  void saveSettings();
  std::unique_ptr<QSettings> openSettings() const;

  StationWindowOptions options_;
  std::unique_ptr<Session> session_;
  std::unique_ptr<StationRunner> runner_;
  std::string library_path_;
  widgets::SceneView* view_ = nullptr;
  widgets::BehaviorPanel* behavior_ = nullptr;
  widgets::PrioritizationPanel* prio_ = nullptr;
  widgets::TelemetryPanel* telemetry_ = nullptr;
  widgets::ScoreBoard* scores_ = nullptr;
  widgets::KnowledgePanel* knowledge_ = nullptr;
  widgets::RunControl* run_ = nullptr;
  widgets::DriveControl* drive_ = nullptr;
  QTimer timer_, panel_timer_;
  double last_telemetry_t_ = -1.0;
  size_t runs_seen_ = 0;       // finished runs of the Session already shown and stored
  long long errors_seen_ = 0;  // Session errors already shown
  std::vector<widgets::RunRecord> past_runs_;
  Mode mode_ = Mode::Manual;
};

}  // namespace ebba::app
