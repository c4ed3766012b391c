// MainWindow: the operator station. The 3D view in the centre; docks for the behavior panel
// and driving, run control, prioritization, score board, knowledge base and telemetry. It
// renders the Station's latest snapshot and state, and turns what the user does into commands
// on the Station's queue; the simulation runs in the StationRunner's worker thread and the GUI
// never waits for it. Layout, robot, track and operator persist (QSettings).
#pragma once

#include <QMainWindow>
#include <QSettings>
#include <QTimer>
#include <memory>
#include <mutex>

#include "app/station/station.h"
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
  double speed = 1.0;         // 0 = as fast as possible
  std::string settings_file;  // QSettings file (tests); empty: the user's settings
};

// Station-thread side of the window: recorder, configurators, scorer (see gui_main_window.cpp).
struct StationExtras;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(const StationWindowOptions& options, QWidget* parent = nullptr);
  ~MainWindow() override;

  Station& station() { return *station_; }
  StationRunner& runner() { return *runner_; }
  widgets::SceneView* sceneView() const { return view_; }
  widgets::BehaviorPanel* behaviorPanel() const { return behavior_; }
  widgets::PrioritizationPanel* prioritizationPanel() const { return prio_; }
  widgets::ScoreBoard* scoreBoard() const { return scores_; }
  widgets::KnowledgePanel* knowledgePanel() const { return knowledge_; }
  widgets::RunControl* runControl() const { return run_; }
  const std::string& libraryPath() const { return library_path_; }

  // Thread-safe views of the station-thread extras, for the panels and tests.
  long long experiencesRecorded() const;
  std::string modeName() const;
  std::array<double, 10> configuratorWeights() const;

  // Station-thread actions (posted).
  void setRecording(bool on);
  void setMode(int mode);  // 0 manual, 1 case-based, 2 model-based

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
  std::unique_ptr<Station> station_;
  std::unique_ptr<StationRunner> runner_;
  std::shared_ptr<StationExtras> extras_;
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
  bool reported_ = false;  // the final report of this traversal was shown
  std::vector<widgets::RunRecord> past_runs_;
  int mode_ = 0;
};

}  // namespace ebba::app
