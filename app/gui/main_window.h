// MainWindow: the operator station, a front end over a Session. The 3D view takes most of the
// window; one column of docks beside it: run control on top, and below it the behavior panel
// (with driving), score board, knowledge base, prioritization and telemetry as tabs. It renders
// the Station's latest snapshot and the Session's published view, and turns what the user does into
// Session commands; the simulation runs in the StationRunner's worker thread and the GUI never
// waits for it. It computes nothing the Session computes. Layout, robot, track and operator persist
// (QSettings). The behavior library is checked before anything runs: one that cannot be used is
// refused with a dialog, and the station then runs without one (nothing can be recorded, no
// autonomous mode) instead of losing what the operator believes is being recorded. Every error is
// shown once, in a dialog and on stderr.
#pragma once

#include <QMainWindow>
#include <QMessageBox>
#include <QPointer>
#include <QSettings>
#include <QTimer>
#include <memory>
#include <mutex>
#include <optional>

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

class QAction;
class QDockWidget;

namespace ebba::app {

struct StationWindowOptions {
  std::string robot = "hexapod";
  std::string track = "flat";
  std::string library;  // behavior library file (default: ebba-<robot>.ebba in the data folder)
  std::string operator_name;
  bool gl = true;
  double speed = 1.0;  // 0 = as fast as possible
  // The configurators' options (k, merge, velocity source, the model-based search's, ...; the
  // mode and learning are the window's), as ebba run takes them (configurator_options.h).
  AutonomousOptions autonomous;
  // The mode to start in; an autonomous one follows the path from the start (refused with a
  // dialog, and manual, without a usable library).
  Mode mode = Mode::Manual;
  std::string settings_file;  // QSettings file (tests); empty: the user's settings
  // Restore the saved window geometry and dock layout (false: the default layout, e.g. for a
  // screenshot that must look the same on every machine).
  bool restore_layout = true;
  // The window's size in pixels, bounded by the screen (0: the saved or the default size).
  int window_width = 0, window_height = 0;
  // Where the state context comes from (ground truth, or the robot's range sensors through the
  // surface map) and the pose that places the sensed points (README: Perception).
  Perception perception = Perception::GroundTruth;
  PerceptionPose perception_pose = PerceptionPose::Truth;
  // The walking controller's options (ebba walk --help: the EDR's inhibition rule, the lift
  // guard, the attitude and COM feedback gains); the thesis' controller by default.
  control::ControllerOptions control;
  // --physics rigid: the defaults every robot was first tuned at, rather than the robot's own
  // physics (robot.yaml `physics:`).
  bool rigid_physics = false;
  // --max-velocity: the trajectory follower's top forward speed (m/s); unset: the robot's
  // (robot.yaml follower: max_velocity_x), also after a switch to another robot.
  std::optional<double> max_velocity;
};

// --window-size: "WxH" in pixels, each side kMinWindowSide to kMaxWindowSide; false (and the
// outputs untouched) for anything else.
inline constexpr int kMinWindowSide = 320, kMaxWindowSide = 16384;
bool parseWindowSize(const std::string& text, int* width, int* height);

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
  // Why the library cannot be used (empty: it can); checked when the window opens.
  const std::string& libraryError() const { return library_error_; }
  bool canRecord() const { return library_error_.empty(); }
  // Shows runs a and b of the library's run history (ids of `ebba kb stats --runs`) compared
  // in the Scores tab; the reason if it cannot (an unknown id, a run without a score trace).
  std::string compareRuns(std::int64_t a, std::int64_t b);
  // Checks that `path` can hold experiences of `robot` recorded with these tags: the folder
  // exists, the file is (or can be created as) an EBBA library of that robot, and its
  // configuration declares the setup, action and motion controller. Returns the reason it
  // cannot (naming the file), or an empty string. Creates a missing library.
  static std::string checkLibrary(const std::string& path, const std::string& robot,
                                  const RecorderOptions& tags);

  // The dock layout's version in the saved window state: a state saved by another layout (an
  // older one, docks on three sides) is ignored and the default layout used instead.
  static constexpr int kLayoutVersion = 2;
  // The window's default size: 1280x800, or less where the screen's available area is smaller.
  static QSize defaultSize(const QRect& available);
  // Resizes and moves the window (frame included) into the available area of its screen.
  void fitToScreen();
  // The whole window as shown, the 3D view included (QWidget::grab leaves the native GL
  // window's area empty).
  QImage screenshot();
  // Hides all docks (the 3D view gets the whole window) or shows again those hidden that way.
  QAction* panelsAction() const { return panels_action_; }

  // The menu's actions (shared by the menu bar, the run control and the keyboard).
  QAction* pauseAction() const { return pause_action_; }
  QAction* step10msAction() const { return step_10ms_action_; }
  QAction* stepCycleAction() const { return step_cycle_action_; }
  QAction* restartRunAction() const { return restart_action_; }
  QAction* quitAction() const { return quit_action_; }
  // View: the sensed surface map (M) and the sensor rays (R); enabled with sensed perception.
  QAction* mapAction() const { return map_action_; }
  QAction* raysAction() const { return rays_action_; }
  // The error dialog shown last (null once closed): non-modal, so nothing waits for it.
  QMessageBox* errorDialog() const { return error_box_; }
  // Errors shown so far (dialogs opened or updated).
  int errorsShown() const { return errors_shown_; }

  // From the Session's latest view (thread-safe).
  long long experiencesRecorded() const;
  std::string modeName() const;  // the mode's label
  std::array<double, 10> configuratorWeights() const;

  // User actions, posted to the Session.
  void setRecording(bool on);
  // An autonomous mode also starts path following; without a library it is refused (a dialog
  // says why) and the mode stays.
  void setMode(Mode mode);
  void setFollowPath(bool on);
  void setPaused(bool paused);
  // Advances the simulation by `seconds` of simulated time (pauses it first if it runs).
  void stepBy(double seconds);
  // Advances by one gait cycle of the behavior that runs (its t_cycle).
  void stepCycle();
  // The robot back at the track's start, standing, and a new run scored from there (the run so
  // far is closed as a mode change would close it).
  void restartRun();
  // Chooses the robot folder `dir` for the next start (the station runs one robot per start;
  // the choice is saved like the Run panel's): the folder must load (robot.yaml and its URDF),
  // else an error dialog names the file and what is wrong, and false is returned. The File
  // menu's "Open robot folder..." asks for the folder and calls this.
  bool openRobotFolder(const QString& dir);
  // The robot (a shipped name or a folder) and the track the next start uses: the ones chosen
  // in the Run panel or with openRobotFolder, else those running. Saved at close.
  const QString& nextRobot() const { return next_robot_; }
  const QString& nextTrack() const { return next_track_; }
  QAction* openRobotAction() const { return open_robot_action_; }
  // Shows an error: stderr, the status bar and one non-modal dialog (a dialog already open is
  // updated with the latest error rather than another one opened).
  void showError(const QString& title, const QString& text);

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
  // The docks' default arrangement: one column right of the 3D view.
  void defaultLayout();
  // The panel that explains what drives the robot in this mode comes to the front.
  void showPanelsFor(Mode mode);
  void buildMenus();
  void keyPressEvent(QKeyEvent* e) override;
  void saveSettings();
  // Keeps robot and track for the next start and says so in a non-modal message.
  void chooseForNextStart(const QString& robot, const QString& track);
  std::unique_ptr<QSettings> openSettings() const;

  StationWindowOptions options_;
  std::unique_ptr<Session> session_;
  std::unique_ptr<StationRunner> runner_;
  std::string library_path_;
  std::string library_error_;
  QString controller_note_;    // the overlay's controller line (empty: the thesis' controller)
  QString configurator_note_;  // ... and its configurator line (empty: ebba run's defaults)
  widgets::SceneView* view_ = nullptr;
  widgets::BehaviorPanel* behavior_ = nullptr;
  widgets::PrioritizationPanel* prio_ = nullptr;
  widgets::TelemetryPanel* telemetry_ = nullptr;
  widgets::ScoreBoard* scores_ = nullptr;
  widgets::KnowledgePanel* knowledge_ = nullptr;
  widgets::RunControl* run_ = nullptr;
  widgets::DriveControl* drive_ = nullptr;
  QDockWidget* run_dock_ = nullptr;
  QList<QDockWidget*> tab_docks_;  // the tabbed docks below the run control, in tab order
  QTimer timer_, panel_timer_;
  double last_telemetry_t_ = -1.0;
  size_t runs_seen_ = 0;       // finished runs of the Session already shown and stored
  long long errors_seen_ = 0;  // Session errors already shown
  std::vector<widgets::RunRecord> past_runs_;
  std::vector<app::RunRecord> past_app_runs_;  // the same runs, with the library's traces
  std::string runner_error_seen_;
  Mode mode_ = Mode::Manual;
  // A command posted but not yet seen in the Session's view: the panels keep showing the
  // operator's choice until the view has it, or an error says it failed.
  std::optional<bool> pending_recording_;
  std::optional<Mode> pending_mode_;
  QAction* pause_action_ = nullptr;
  QAction* step_10ms_action_ = nullptr;
  QAction* step_cycle_action_ = nullptr;
  QAction* restart_action_ = nullptr;
  QAction* quit_action_ = nullptr;
  QAction* open_robot_action_ = nullptr;
  QString next_robot_, next_track_;
  QAction* panels_action_ = nullptr;
  QAction* map_action_ = nullptr;
  QAction* rays_action_ = nullptr;
  QList<QDockWidget*> hidden_by_panels_;  // docks the Panels action hid (shown again by it)
  QPointer<QMessageBox> error_box_;
  int errors_in_box_ = 0;
  int errors_shown_ = 0;
};

}  // namespace ebba::app
