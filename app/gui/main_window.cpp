#include "app/gui/main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QKeyEvent>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScreen>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "adaptation/experience_csv.h"
#include "adaptation/features.h"
#include "adaptation/run_trace.h"
#include "app/station/autonomous_mode.h"
#include "app/station/configurator_options.h"
#include "app/station/experience_recorder.h"
#include "app/station/run_scorer.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "core/robot_description.h"
#include "core/units.h"
#include "widgets/behavior_panel.h"
#include "widgets/drive_control.h"
#include "widgets/knowledge_panel.h"
#include "widgets/model_slice_plot.h"
#include "widgets/prioritization_panel.h"
#include "widgets/run_control.h"
#include "widgets/scene_view.h"
#include "widgets/score_board.h"
#include "widgets/telemetry_panel.h"
#include "widgets/widget_types.h"

namespace ebba::app {

namespace {

// The dock column's default width: the widest panel's minimum (the run control, about 400 px)
// with some room; the 3D view gets the rest (850 of 1280 px).
constexpr int kColumnWidth = 430;

std::vector<widgets::FeatureSpec> performanceSpecs() {
  std::vector<widgets::FeatureSpec> v;
  for (const auto& f : adaptation::performanceInfo()) v.push_back({f.name, f.unit, 0.0, 1.0});
  return v;
}

std::vector<widgets::FeatureSpec> contextSpecs() {
  std::vector<widgets::FeatureSpec> v;
  for (const auto& f : adaptation::contextInfo()) v.push_back({f.name, f.unit, 0.0, 1.0});
  return v;
}

std::vector<widgets::FeatureSpec> behaviorSpecs(const control::BehaviorSchema& s) {
  std::vector<widgets::FeatureSpec> v;
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    v.push_back({control::paramInfo()[i].name, control::paramInfo()[i].unit, s.limits(i).min,
                 s.limits(i).max});
  }
  return v;
}

QString defaultLibrary(const std::string& robot) {
  QString dir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
  if (dir.isEmpty()) dir = QDir::homePath() + "/.local/share/ebba";
  QDir().mkpath(dir);
  return dir + "/ebba-" + QString::fromStdString(robot) + ".ebba";
}

// The run control lists the modes in the order of app::modes().
widgets::RunControl::Mode toWidget(Mode m) {
  switch (m) {
    case Mode::Manual:
      return widgets::RunControl::Mode::Manual;
    case Mode::CaseBased:
      return widgets::RunControl::Mode::AutonomousCaseBased;
    case Mode::ModelBased:
      return widgets::RunControl::Mode::AutonomousModelBased;
  }
  return widgets::RunControl::Mode::Manual;
}

Mode fromWidget(widgets::RunControl::Mode m) {
  switch (m) {
    case widgets::RunControl::Mode::Manual:
      return Mode::Manual;
    case widgets::RunControl::Mode::AutonomousCaseBased:
      return Mode::CaseBased;
    case widgets::RunControl::Mode::AutonomousModelBased:
      return Mode::ModelBased;
  }
  return Mode::Manual;
}

widgets::ScoreValues toWidget(const RunScores& s) {
  widgets::ScoreValues v;
  v.accuracy = s.accuracy / 100.0;
  v.efficiency = s.efficiency / 100.0;
  v.stability = s.stability / 100.0;
  v.completed = s.completed ? 1.0 : s.progress;
  v.overall = s.overall / 100.0;
  v.failures = s.failures;
  return v;
}

widgets::RunRecord toWidget(const app::RunRecord& r) {
  widgets::RunRecord w;
  w.date = QString::fromStdString(r.started_utc);
  w.operator_name = QString::fromStdString(r.operator_name);
  w.mode = modeLabel(r.mode);
  w.track = QString::fromStdString(r.track);
  w.scores = toWidget(r.scores);
  w.duration_s = r.duration_s;
  if (r.trace) {
    w.trace.reserve(r.trace->size());
    for (const adaptation::RunTracePoint& p : *r.trace) {
      w.trace.push_back({p.s_m, p.t_s, p.accuracy / 100.0, p.efficiency / 100.0,
                         p.stability / 100.0, p.overall / 100.0, p.failures});
    }
  }
  return w;
}

// How run B fared against run A along the path both covered, one line per score (the
// comparison's order: overall, accuracy, efficiency, stability).
QStringList leadLines(const app::RunRecord& a, const app::RunRecord& b) {
  QStringList out;
  if (!a.trace || !b.trace) return out;
  for (const auto& [score, name] : adaptation::kTraceScores) {
    const adaptation::TraceComparison c = adaptation::compareTraces(*a.trace, *b.trace, 1.0, score);
    if (c.rows.empty()) {
      out << QObject::tr("The two runs share no stretch of path.");
      continue;
    }
    const double mean = c.mean_difference, end = c.end_difference;
    QString line = QObject::tr(
                       "Over the %1 m both covered, B's %2 is %3 points %4 A's on average, "
                       "%5 points %6 at %7 m.")
                       .arg(c.common_m, 0, 'f', 1)
                       .arg(name)
                       .arg(std::abs(mean), 0, 'f', 1)
                       .arg(mean >= 0 ? QObject::tr("above") : QObject::tr("below"))
                       .arg(std::abs(end), 0, 'f', 1)
                       .arg(end >= 0 ? QObject::tr("above") : QObject::tr("below"))
                       .arg(c.rows.back().s_m, 0, 'f', 1);
    if (!c.lead_changes_m.empty()) {
      line += QObject::tr(" The lead changed %n time(s).", nullptr,
                          static_cast<int>(c.lead_changes_m.size()));
    }
    out << line;
  }
  return out;
}

QStringList toList(const std::vector<std::string>& v) {
  QStringList l;
  for (const auto& s : v) l << QString::fromStdString(s);
  return l;
}

// The overlay's line for a controller other than the thesis' (empty for the thesis'), so that
// the operator knows what records.
QString controllerNote(const control::ControllerOptions& c) {
  const control::ControllerOptions thesis;
  QStringList parts;
  if (c.edr_inhibition != thesis.edr_inhibition)
    parts << MainWindow::tr("%1 rule").arg(
        QString::fromLatin1(control::edrInhibitionName(c.edr_inhibition)));
  if (c.lift_guard_s != thesis.lift_guard_s || c.lift_guard_margin != thesis.lift_guard_margin)
    parts << MainWindow::tr("lift guard %1 s, %2 m").arg(c.lift_guard_s).arg(c.lift_guard_margin);
  if (c.attitude_gain != thesis.attitude_gain)
    parts << MainWindow::tr("attitude gain %1").arg(c.attitude_gain);
  if (c.gravity_com_rate != thesis.gravity_com_rate)
    parts << MainWindow::tr("COM feedback %1/s").arg(c.gravity_com_rate);
  return parts.isEmpty() ? QString() : MainWindow::tr("controller: %1").arg(parts.join(", "));
}

}  // namespace

MainWindow::MainWindow(const StationWindowOptions& options, QWidget* parent)
    : QMainWindow(parent),
      options_(options),
      next_robot_(QString::fromStdString(options.robot)),
      next_track_(QString::fromStdString(options.track)) {
  setObjectName("ebbaStationWindow");
  qRegisterMetaType<control::Behavior>();
  qRegisterMetaType<widgets::Weights>();
  const Scenario scenario = loadScenario(options_.robot, options_.track);
  library_path_ = options_.library.empty() ? defaultLibrary(scenario.robot->name).toStdString()
                                           : options_.library;
  SessionOptions so;
  so.recorder.operator_name = options_.operator_name.empty() ? "operator" : options_.operator_name;
  // A library that cannot hold this robot's experiences is refused now, not at the first
  // experience: the Session then runs without one and the window says so.
  library_error_ = checkLibrary(library_path_, scenario.robot->name, so.recorder);
  so.library = library_error_.empty() ? library_path_ : std::string();
  so.autonomous = options_.autonomous;
  so.station.evaluation.perception = options_.perception;
  so.station.evaluation.perception_pose = options_.perception_pose;
  so.station.perception_overlays = options_.perception == Perception::Sensed;
  so.station.control = options_.control;
  if (options_.rigid_physics) so.station.sim.physics = sim::PhysicsParams{};
  so.station.follow_max_velocity_x = options_.max_velocity;
  controller_note_ = controllerNote(options_.control);
  // The configurators' options that are not ebba run's defaults, named in the overlay as the
  // controller's are (they decide what the autonomous modes do).
  const std::string conf = configuratorDifferences(options_.autonomous, true);
  if (!conf.empty()) {
    configurator_note_ = tr("configurator: %1").arg(QString::fromStdString(conf.substr(2)));
  }
  // The start mode is the Session's from its first step: no run of another mode before it.
  const bool startAutonomous = isAutonomous(options_.mode) && library_error_.empty();
  if (startAutonomous) so.mode = options_.mode;
  session_ = std::make_unique<Session>(scenario, so);
  mode_ = session_->mode();
  if (startAutonomous) session_->station().setFollowPath(true);
  runner_ = std::make_unique<StationRunner>(session_->station());
  runner_->setSpeed(options_.speed);
  setWindowTitle(QString("EBBA operator station - %1 on %2")
                     .arg(QString::fromStdString(scenario.robot->name),
                          QString::fromStdString(scenario.track->name)));
  view_ = new widgets::SceneView(this, options_.gl);
  view_->setObjectName("sceneView");
  setCentralWidget(view_);
  buildDocks();
  buildMenus();
  statusBar()->showMessage(
      tr("W/S A/D Q/E or arrows: drive   Space: stop   F/O/T: follow, orbit, top view   "
         "P: pause   . / ,: step 10 ms / one cycle"));
  if (!library_error_.empty()) {
    knowledge_->recordButton()->setEnabled(false);
    knowledge_->recordButton()->setToolTip(
        tr("Nothing can be recorded: %1").arg(QString::fromStdString(library_error_)));
    // Once the window is up (the dialog belongs on top of it).
    const QString text =
        tr("The behavior library cannot be used, so nothing will be recorded and the autonomous "
           "modes are off:\n\n%1")
            .arg(QString::fromStdString(library_error_));
    QTimer::singleShot(0, this, [this, text] { showError(tr("Behavior library"), text); });
  }
  behavior_->setReadOnly(isAutonomous(mode_));
  run_->setMode(toWidget(mode_));
  run_->setFollowPath(startAutonomous);
  if (isAutonomous(options_.mode) && !startAutonomous) {
    QTimer::singleShot(0, this, [this] { setMode(options_.mode); });  // says why not
  }
  view_->setSnapshot(station().snapshot());

  const std::unique_ptr<QSettings> settingsFile = openSettings();
  QSettings& settings = *settingsFile;
  const bool sized = options_.window_width > 0 && options_.window_height > 0;
  if (sized || !options_.restore_layout ||
      !restoreGeometry(settings.value("window/geometry").toByteArray())) {
    const QScreen* screen = QGuiApplication::primaryScreen();
    const QRect available = screen ? screen->availableGeometry() : QRect(0, 0, 1280, 800);
    resize(sized ? QSize(options_.window_width, options_.window_height).boundedTo(available.size())
                 : defaultSize(available));
  }
  // Past runs of this library: its run history (the Session adds each run it finishes).
  for (const app::RunRecord& r : *session_->view()->history) {
    past_runs_.push_back(toWidget(r));
    past_app_runs_.push_back(r);
  }
  scores_->setPastRuns(past_runs_);
  connect(scores_, &widgets::ScoreBoard::compareRequested, this, [this](int a, int b) {
    if (a < 0 || b < 0 || a >= int(past_app_runs_.size()) || b >= int(past_app_runs_.size()))
      return;
    scores_->showComparison(a, b, leadLines(past_app_runs_[a], past_app_runs_[b]));
  });
  // A state saved by another version of the layout is refused by restoreState (it compares the
  // version): the default layout stays, rather than docks restored on three sides.
  if (options_.restore_layout) {
    restoreState(settings.value("window/state").toByteArray(), kLayoutVersion);
  }
  if (isAutonomous(mode_)) showPanelsFor(mode_);

  // 3D view at display rate, panels at 10 Hz: both only read the latest published state.
  timer_.setInterval(16);
  connect(&timer_, &QTimer::timeout, this, &MainWindow::refresh);
  timer_.start();
  panel_timer_.setInterval(100);
  connect(&panel_timer_, &QTimer::timeout, this, &MainWindow::refreshPanels);
  panel_timer_.start();
  runner_->start();
}

MainWindow::~MainWindow() {
  runner_->stop();
  // The simulation thread is gone: this thread owns the Session now. The run so far joins the
  // library's run history, as a mode change would close it.
  try {
    session_->apply(command::NewRun{});
  } catch (const std::exception& e) {
    std::cerr << "ebba-station: error: " << e.what() << "\n";
  }
}

std::string MainWindow::checkLibrary(const std::string& path, const std::string& robot,
                                     const RecorderOptions& tags) {
  namespace fs = std::filesystem;
  try {
    if (path.empty()) return "no library file given";
    std::error_code ec;
    const fs::path file(path);
    if (fs::is_directory(file, ec)) return path + ": is a folder, not a library file";
    if (!fs::exists(file, ec)) {
      const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
      if (!fs::is_directory(dir, ec)) {
        return path + ": the folder " + dir.string() + " does not exist";
      }
    }
    const adaptation::BehaviorLibrary lib = ExperienceRecorder::openOrCreate(path, robot);
    const adaptation::LibraryConfig& c = lib.config();
    auto declared = [](const auto& list, const std::string& name) {
      return std::any_of(list.begin(), list.end(), [&](const auto& x) { return x.name == name; });
    };
    if (!declared(c.setups, tags.setup)) {
      return path + ": the library declares no setup '" + tags.setup + "'";
    }
    if (!declared(c.actions, tags.action)) {
      return path + ": the library declares no action '" + tags.action + "'";
    }
    if (!declared(c.motion_controllers, tags.motion_controller)) {
      return path + ": the library declares no motion controller '" + tags.motion_controller + "'";
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

void MainWindow::buildDocks() {
  // Every dock in one column right of the 3D view (not on three sides of it, where the view kept
  // a fifth of the window): the run control on top, the panels below it as tabs. The right
  // column spans the window's height, so a telemetry dock moved to the bottom stays under the
  // view only.
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks |
                 QMainWindow::AllowNestedDocks);
  setTabPosition(Qt::RightDockWidgetArea, QTabWidget::North);
  setTabPosition(Qt::LeftDockWidgetArea, QTabWidget::North);
  setCorner(Qt::TopRightCorner, Qt::RightDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
  auto dock = [this](QWidget* w, const QString& title, const QString& name) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    d->setWidget(w);
    addDockWidget(Qt::RightDockWidgetArea, d);
    return d;
  };
  const auto& schema = station().controller().schema();
  behavior_ = new widgets::BehaviorPanel(this);
  behavior_->setSchema(schema);
  behavior_->setPresetDirectory(QString::fromStdString(resourceRoot() + "/behaviors"));
  drive_ = new widgets::DriveControl(this);
  drive_->attachTo(view_);
  // Drive keys work window-wide, except while a text field is being edited.
  drive_->routeKeysFrom(this);
  auto* left = new QWidget(this);
  auto* ll = new QVBoxLayout(left);
  ll->setContentsMargins(0, 0, 0, 0);
  ll->addWidget(behavior_, 1);
  ll->addWidget(drive_);
  QDockWidget* behaviorDock = dock(left, tr("Behavior"), "behaviorDock");

  run_ = new widgets::RunControl(this);
  run_->setRobots(toList(shippedRobots()), QString::fromStdString(options_.robot));
  run_->setTracks(toList(shippedTracks()), QString::fromStdString(options_.track));
  run_->setSpeed(options_.speed);
  // A few rows that need no more height than they have: the tabs below take the rest.
  run_->setMaximumHeight(run_->sizeHint().height());
  run_dock_ = dock(run_, tr("Run"), "runDock");
  prio_ = new widgets::PrioritizationPanel(performanceSpecs(), this);
  QDockWidget* prioDock = dock(prio_, tr("Priorities"), "prioritizationDock");
  scores_ = new widgets::ScoreBoard(this);
  scores_->setOperatorName(QString::fromStdString(session_->options().recorder.operator_name));
  QDockWidget* scoreDock = dock(scores_, tr("Scores"), "scoreDock");
  knowledge_ = new widgets::KnowledgePanel(this);
  knowledge_->setFeatures(contextSpecs(), performanceSpecs());
  knowledge_->setLibraryPath(QString::fromStdString(library_path_));
  // The model slice's axes are the Session's to compute (thesis fig. 7.3).
  knowledge_->modelSlice()->setParameters(behaviorSpecs(schema),
                                          static_cast<int>(control::Param::t_cycle));
  knowledge_->modelSlice()->setFeatures(performanceSpecs(), 0);
  connect(knowledge_->modelSlice(), &widgets::ModelSlicePlot::selectionChanged, this,
          [this](int param, int feature) {
            session_->post(command::SetSliceAxes{param, feature});
          });
  knowledge_->setOperatorName(QString::fromStdString(session_->options().recorder.operator_name));
  QDockWidget* knowledgeDock = dock(knowledge_, tr("Knowledge"), "knowledgeDock");
  telemetry_ = new widgets::TelemetryPanel(this);
  telemetry_->setSeries(widgets::TelemetryPanel::Group::Performance, performanceSpecs());
  telemetry_->setSeries(widgets::TelemetryPanel::Group::Context, contextSpecs());
  telemetry_->setSeries(widgets::TelemetryPanel::Group::Behavior, behaviorSpecs(schema));
  QDockWidget* telemetryDock = dock(telemetry_, tr("Telemetry"), "telemetryDock");
  tab_docks_ = {behaviorDock, scoreDock, knowledgeDock, prioDock, telemetryDock};
  defaultLayout();

  // User actions go to the Session as typed commands.
  connect(behavior_, &widgets::BehaviorPanel::behaviorEdited, this,
          [this](const control::Behavior& b) { session_->post(command::SetBehavior{b}); });
  connect(drive_, &widgets::DriveControl::velocityCommand, this,
          [this](double vx, double vy, double vrot) {
            session_->post(command::Drive{{vx, vy, deg2rad(vrot)}});
          });
  connect(drive_, &widgets::DriveControl::stopRequested, this,
          [this] { session_->post(command::Stop{}); });
  connect(run_, &widgets::RunControl::pauseToggled, this, [this](bool p) { setPaused(p); });
  // The Run dock's Step is the menu's Step 10 ms: one physics step (1 ms) is invisible.
  connect(run_, &widgets::RunControl::stepRequested, this, [this] { stepBy(0.010); });
  connect(run_, &widgets::RunControl::speedChanged, this,
          [this](double f) { runner_->setSpeed(f); });
  connect(run_, &widgets::RunControl::resetToPathRequested, this,
          [this] { session_->post(command::ResetToPath{}); });
  connect(run_, &widgets::RunControl::followPathToggled, this,
          [this](bool on) { setFollowPath(on); });
  connect(run_, &widgets::RunControl::modeChanged, this,
          [this](widgets::RunControl::Mode m) { setMode(fromWidget(m)); });
  connect(run_, &widgets::RunControl::learningToggled, this,
          [this](bool on) { session_->post(command::SetLearning{on}); });
  connect(run_, &widgets::RunControl::robotSelected, this,
          [this](const QString& r) { chooseForNextStart(r, next_track_); });
  connect(run_, &widgets::RunControl::trackSelected, this,
          [this](const QString& t) { chooseForNextStart(next_robot_, t); });
  connect(prio_, &widgets::PrioritizationPanel::prioritizationChanged, this,
          [this](const widgets::Weights& w) {
            adaptation::Prioritization p = session_->view()->prioritization;
            p.name = "custom";
            p.w = w;
            session_->post(command::SetPrioritization{p});
          });
  connect(knowledge_, &widgets::KnowledgePanel::recordingToggled, this,
          [this](bool on) { setRecording(on); });
  connect(knowledge_, &widgets::KnowledgePanel::operatorNameChanged, this,
          [this](const QString& n) {
            scores_->setOperatorName(n);
            session_->post(command::SetOperator{n.toStdString()});
          });
  connect(knowledge_, &widgets::KnowledgePanel::exportRequested, this, [this](const QString& f) {
    if (!library_error_.empty()) {
      showError(tr("Export"), QString::fromStdString(library_error_));
      return;
    }
    try {
      auto lib = ExperienceRecorder::openOrCreate(library_path_, session_->view()->robot);
      adaptation::ExperienceFilter filter;
      filter.setup = "sim";
      const auto n = adaptation::exportExperienceCsv(lib, filter, f.toStdString());
      statusBar()->showMessage(tr("exported %1 experiences to %2").arg(n).arg(f), 5000);
    } catch (const std::exception& e) {
      showError(tr("Export"), QString::fromStdString(e.what()));
    }
  });
  connect(knowledge_, &widgets::KnowledgePanel::mergeRequested, this, [this](const QString& f) {
    if (!library_error_.empty()) {
      showError(tr("Merge"), QString::fromStdString(library_error_));
      return;
    }
    try {
      auto lib = ExperienceRecorder::openOrCreate(library_path_, session_->view()->robot);
      const auto n = lib.mergeFrom(f.toStdString());
      statusBar()->showMessage(tr("merged %1 experiences from %2").arg(n).arg(f), 5000);
    } catch (const std::exception& e) {
      showError(tr("Merge"), QString::fromStdString(e.what()));
    }
  });
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  open_robot_action_ = file->addAction(tr("Open &robot folder..."));
  open_robot_action_->setObjectName("actionOpenRobot");
  open_robot_action_->setToolTip(
      tr("A folder with robot.yaml and its URDF (ebba robot init makes one from a URDF); the "
         "station uses it from the next start"));
  connect(open_robot_action_, &QAction::triggered, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Open robot folder"));
    if (!dir.isEmpty()) openRobotFolder(dir);
  });
  file->addSeparator();
  quit_action_ = file->addAction(tr("&Quit"));
  quit_action_->setObjectName("actionQuit");
  quit_action_->setShortcut(QKeySequence::Quit);
  quit_action_->setShortcutContext(Qt::ApplicationShortcut);
  connect(quit_action_, &QAction::triggered, this, &QWidget::close);

  // One pause action for the menu, the key P and the run control's button: they cannot
  // disagree about whether the simulation runs.
  QMenu* sim = menuBar()->addMenu(tr("&Simulation"));
  pause_action_ = sim->addAction(tr("&Pause"));
  pause_action_->setObjectName("actionPause");
  pause_action_->setCheckable(true);
  pause_action_->setShortcut(QKeySequence(Qt::Key_P));
  connect(pause_action_, &QAction::toggled, this, [this](bool p) {
    runner_->setPaused(p);
    run_->setPaused(p);
  });
  step_10ms_action_ = sim->addAction(tr("Step &10 ms"));
  step_10ms_action_->setObjectName("actionStep10ms");
  step_10ms_action_->setShortcut(QKeySequence(Qt::Key_Period));
  step_10ms_action_->setToolTip(tr("Pause and advance 10 ms of simulated time"));
  connect(step_10ms_action_, &QAction::triggered, this, [this] { stepBy(0.010); });
  step_cycle_action_ = sim->addAction(tr("Step one &cycle"));
  step_cycle_action_->setObjectName("actionStepCycle");
  step_cycle_action_->setShortcut(QKeySequence(Qt::Key_Comma));
  step_cycle_action_->setToolTip(tr("Pause and advance one gait cycle (t_cycle)"));
  connect(step_cycle_action_, &QAction::triggered, this, [this] { stepCycle(); });
  sim->addSeparator();
  restart_action_ = sim->addAction(tr("&Restart run"));
  restart_action_->setObjectName("actionRestartRun");
  restart_action_->setShortcut(QKeySequence(Qt::CTRL + Qt::Key_R));
  restart_action_->setToolTip(tr("The robot back to the track's start and the scores reset"));
  connect(restart_action_, &QAction::triggered, this, [this] { restartRun(); });

  QMenu* view = menuBar()->addMenu(tr("&View"));
  // One key for the whole column: the 3D view gets the window, and the same docks come back.
  panels_action_ = view->addAction(tr("&Panels"));
  panels_action_->setObjectName("actionPanels");
  panels_action_->setCheckable(true);
  panels_action_->setChecked(true);
  panels_action_->setShortcut(QKeySequence(Qt::Key_F9));
  panels_action_->setToolTip(
      tr("Hide all panels (the 3D view gets the window) or show them again"));
  connect(panels_action_, &QAction::toggled, this, [this](bool show) {
    if (!show) {
      hidden_by_panels_.clear();
      for (QDockWidget* d : findChildren<QDockWidget*>()) {
        if (d->isHidden()) continue;
        hidden_by_panels_ << d;
        d->hide();
      }
      return;
    }
    const QList<QDockWidget*> docks =
        hidden_by_panels_.isEmpty() ? findChildren<QDockWidget*>() : hidden_by_panels_;
    for (QDockWidget* d : docks) d->show();
    hidden_by_panels_.clear();
  });
  view->addSeparator();
  // The robot's perception in the 3D view: what the sensed map holds, and where the sensors
  // look. Only sensed perception has them (ground truth scans nothing).
  const bool sensed = options_.perception == Perception::Sensed;
  const QString why = tr(" (start the station with --perception sensed)");
  auto overlayAction = [&](const QString& title, const char* name, Qt::Key key, const QString& tip,
                           void (widgets::SceneView::*show)(bool)) {
    QAction* a = view->addAction(title);
    a->setObjectName(name);
    a->setCheckable(true);
    a->setShortcut(QKeySequence(key));
    a->setEnabled(sensed);
    a->setToolTip(tip + (sensed ? QString() : why));
    connect(a, &QAction::toggled, this, [this, show](bool on) {
      (view_->*show)(on);
      refresh();
    });
    return a;
  };
  map_action_ = overlayAction(tr("Sensed &map"), "actionSensedMap", Qt::Key_M,
                              tr("The surface map built from the range sensors: one square per "
                                 "surface patch, coloured by height (blue low, red high)"),
                              &widgets::SceneView::setShowMap);
  rays_action_ = overlayAction(tr("Sensor &rays"), "actionSensorRays", Qt::Key_R,
                               tr("The latest scan of each range sensor: orange rays end at a "
                                  "return, grey ones at the sensor's range"),
                               &widgets::SceneView::setShowRays);
  view->addSeparator();
  view->addAction(run_dock_->toggleViewAction());
  for (QDockWidget* d : tab_docks_) view->addAction(d->toggleViewAction());
  view->addSeparator();
  QAction* reset = view->addAction(tr("&Default layout"));
  reset->setObjectName("actionDefaultLayout");
  reset->setToolTip(tr("Every panel back in the column beside the 3D view"));
  connect(reset, &QAction::triggered, this, [this] {
    panels_action_->setChecked(true);
    defaultLayout();
  });
}

bool parseWindowSize(const std::string& text, int* width, int* height) {
  const size_t x = text.find_first_of("xX");
  if (x == std::string::npos || x == 0 || x + 1 >= text.size() || x > 5 || text.size() - x > 6)
    return false;
  auto side = [](const std::string& digits, int* out) {
    if (digits.find_first_not_of("0123456789") != std::string::npos) return false;
    const int v = std::stoi(digits);  // at most 5 digits: no overflow
    if (v < kMinWindowSide || v > kMaxWindowSide) return false;
    *out = v;
    return true;
  };
  int w = 0, h = 0;
  if (!side(text.substr(0, x), &w) || !side(text.substr(x + 1), &h)) return false;
  *width = w;
  *height = h;
  return true;
}

QSize MainWindow::defaultSize(const QRect& available) {
  return QSize(1280, 800).boundedTo(available.size());
}

QImage MainWindow::screenshot() {
  QImage img = grab().toImage();
  if (view_->isVisible()) view_->drawViewInto(img, this);
  return img;
}

void MainWindow::fitToScreen() {
  const QScreen* s = screen();
  if (!s) s = QGuiApplication::primaryScreen();
  if (!s) return;
  const QRect avail = s->availableGeometry();
  // The frame a window manager adds (none before the window is shown, or without one).
  const QSize frame = frameGeometry().size() - geometry().size();
  const QSize fit = size().boundedTo(avail.size() - frame);
  if (fit != size()) resize(fit);
  QRect f = frameGeometry();
  if (f.right() > avail.right()) f.moveRight(avail.right());
  if (f.bottom() > avail.bottom()) f.moveBottom(avail.bottom());
  if (f.left() < avail.left()) f.moveLeft(avail.left());
  if (f.top() < avail.top()) f.moveTop(avail.top());
  if (f.topLeft() != frameGeometry().topLeft()) move(f.topLeft());
}

void MainWindow::defaultLayout() {
  // The run control (a few rows) on top of the column, the panels below it as tabs; the column
  // kColumnWidth wide (or what the widest panel needs), so the 3D view keeps about two thirds
  // of a 1280x800 window. The operators of thesis 4.4.2 had a real-size 3D view and two touch
  // screens for telemetry and parameters; on one screen the view comes first.
  for (QDockWidget* d : findChildren<QDockWidget*>()) {
    d->setFloating(false);
    if (dockWidgetArea(d) != Qt::RightDockWidgetArea) addDockWidget(Qt::RightDockWidgetArea, d);
  }
  splitDockWidget(run_dock_, tab_docks_.front(), Qt::Vertical);
  for (int i = 1; i < tab_docks_.size(); ++i) tabifyDockWidget(tab_docks_.front(), tab_docks_[i]);
  for (QDockWidget* d : findChildren<QDockWidget*>()) d->show();
  tab_docks_.front()->raise();
  int column = kColumnWidth;
  for (QDockWidget* d : findChildren<QDockWidget*>()) {
    column = std::max(column, d->minimumSizeHint().width());
  }
  resizeDocks({run_dock_}, {column}, Qt::Horizontal);
  resizeDocks({run_dock_, tab_docks_.front()}, {run_dock_->sizeHint().height(), height()},
              Qt::Vertical);
}

std::string MainWindow::compareRuns(std::int64_t a, std::int64_t b) {
  int index[2] = {-1, -1};
  const std::int64_t ids[2] = {a, b};
  for (int k = 0; k < 2; ++k) {
    for (size_t i = 0; i < past_app_runs_.size(); ++i) {
      if (past_app_runs_[i].library_id == ids[k]) index[k] = static_cast<int>(i);
    }
    if (index[k] < 0) {
      return "no run " + std::to_string(ids[k]) + " in " +
             (library_path_.empty() ? std::string("the library") : library_path_) +
             " (ebba kb stats --runs lists them)";
    }
    const auto& trace = past_app_runs_[index[k]].trace;
    if (!trace || trace->empty()) {
      return "run " + std::to_string(ids[k]) +
             " has no score trace (stored before schema version 3)";
    }
  }
  scores_->showComparison(index[0], index[1],
                          leadLines(past_app_runs_[index[0]], past_app_runs_[index[1]]));
  findChild<QDockWidget*>("scoreDock")->raise();
  return {};
}

void MainWindow::showPanelsFor(Mode mode) {
  // Manual: the behavior the operator tunes. Autonomous: why the configurator chose what runs
  // (the case ranking, thesis 5.2; the model's slice, thesis fig. 7.3).
  QDockWidget* behaviorDock = tab_docks_.front();
  QDockWidget* knowledgeDock = findChild<QDockWidget*>("knowledgeDock");
  switch (mode) {
    case Mode::Manual:
      behaviorDock->raise();
      break;
    case Mode::CaseBased:
      knowledge_->showPage(widgets::KnowledgePanel::Page::CaseRanking);
      knowledgeDock->raise();
      break;
    case Mode::ModelBased:
      knowledge_->showPage(widgets::KnowledgePanel::Page::ModelSlice);
      knowledgeDock->raise();
      break;
  }
}

void MainWindow::chooseForNextStart(const QString& robot, const QString& track) {
  next_robot_ = robot;
  next_track_ = track;
  auto* box = new QMessageBox(
      QMessageBox::Information, tr("Robot and track"),
      tr("Start the station again to use %1 on %2; the choice is kept.").arg(robot, track),
      QMessageBox::Ok, this);
  box->setObjectName("ebbaNextStartDialog");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setModal(false);
  box->show();
  const std::unique_ptr<QSettings> s = openSettings();
  s->setValue("station/robot", robot);
  s->setValue("station/track", track);
}

bool MainWindow::openRobotFolder(const QString& dir) {
  const QString path = QFileInfo(dir).absoluteFilePath();
  try {
    loadRobotDescription(path.toStdString());
  } catch (const InputError& e) {
    showError(tr("Open robot folder"),
              tr("%1 is not a robot EBBA can load:\n%2").arg(path, QString::fromUtf8(e.what())));
    return false;
  }
  run_->addRobotFolder(path);
  chooseForNextStart(path, next_track_);
  return true;
}

void MainWindow::showError(const QString& title, const QString& text) {
  std::cerr << "ebba-station: error: " << text.toStdString() << "\n";
  statusBar()->showMessage(QString(text).replace('\n', ' '), 10000);
  ++errors_shown_;
  if (error_box_ && error_box_->isVisible()) {
    // Errors in a row (e.g. every experience failing to store) update the one dialog.
    ++errors_in_box_;
    error_box_->setWindowTitle(title);
    error_box_->setText(text);
    error_box_->setInformativeText(
        tr("%1 errors since this dialog opened; the latest is shown.").arg(errors_in_box_));
    return;
  }
  errors_in_box_ = 1;
  auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, this);
  box->setObjectName("ebbaErrorDialog");
  box->setAttribute(Qt::WA_DeleteOnClose);
  // Non-modal: the station keeps running (and a test keeps going) while it is open.
  box->setModal(false);
  box->show();
  error_box_ = box;
}

void MainWindow::setRecording(bool on) {
  if (on && !library_error_.empty()) {
    knowledge_->setRecording(false);
    statusBar()->showMessage(
        tr("Nothing can be recorded: %1").arg(QString::fromStdString(library_error_)), 10000);
    return;
  }
  if (on) {
    // The file may have changed since the window opened (replaced, moved, another robot's).
    const std::string why =
        checkLibrary(library_path_, session_->view()->robot, session_->options().recorder);
    if (!why.empty()) {
      knowledge_->setRecording(false);
      showError(tr("Recording"),
                tr("Recording cannot start:\n\n%1").arg(QString::fromStdString(why)));
      return;
    }
  }
  pending_recording_ = on;
  knowledge_->setRecording(on);
  session_->post(command::SetRecording{on});
}

void MainWindow::setMode(Mode mode) {
  if (isAutonomous(mode) && !library_error_.empty()) {
    run_->setMode(toWidget(mode_));
    showError(tr("Autonomous mode"),
              tr("The %1 mode needs a behavior library; the station stays in %2 mode:\n\n%3")
                  .arg(modeLabel(mode), modeLabel(mode_), QString::fromStdString(library_error_)));
    return;
  }
  mode_ = mode;
  pending_mode_ = mode;
  behavior_->setReadOnly(isAutonomous(mode));
  run_->setMode(toWidget(mode));
  session_->post(command::SetMode{mode});
  showPanelsFor(mode);
  if (isAutonomous(mode)) {
    // An autonomous mode is the configurator driving along the path (thesis 5.3.1): it follows
    // the path if the mode could be switched on (it stays manual otherwise, with the error).
    Session* session = session_.get();
    station().post([session, mode](Station& st) {
      if (session->mode() == mode) st.setFollowPath(true);
    });
    run_->setFollowPath(true);
    statusBar()->showMessage(tr("%1 mode: following the path").arg(modeLabel(mode)), 5000);
  }
}

void MainWindow::setFollowPath(bool on) {
  run_->setFollowPath(on);
  session_->post(command::FollowPath{on});
}

void MainWindow::setPaused(bool paused) {
  pause_action_->setChecked(paused);  // toggles the runner and the run control's button
}

void MainWindow::stepBy(double seconds) {
  setPaused(true);
  runner_->singleStep(seconds);
}

void MainWindow::stepCycle() {
  const auto st = station().state();
  stepBy(st ? st->applied[control::Param::t_cycle] : 1.0);
}

void MainWindow::restartRun() {
  // The run so far is closed (and kept if it got anywhere) where the robot is; then the robot
  // stands at the start, and the new run's scorer counts from there.
  session_->post(command::NewRun{});
  station().post([](Station& st) { st.restartAtStart(); });
  // Commands apply at a step boundary: while paused, one physics step shows the restart.
  if (runner_->paused()) runner_->singleStep();
  statusBar()->showMessage(tr("Run restarted at the start of the track"), 5000);
}

std::unique_ptr<QSettings> MainWindow::openSettings() const {
  // The user's settings, or a test's own file.
  if (options_.settings_file.empty()) return std::make_unique<QSettings>();
  return std::make_unique<QSettings>(QString::fromStdString(options_.settings_file),
                                     QSettings::IniFormat);
}

long long MainWindow::experiencesRecorded() const {
  return session_->view()->recorded;
}

std::string MainWindow::modeName() const {
  return modeLabel(session_->view()->mode);
}

std::array<double, 10> MainWindow::configuratorWeights() const {
  return session_->view()->prioritization.w;
}

void MainWindow::refresh() {
  auto snap = station().snapshot();
  view_->setSnapshot(snap);
  const auto v = session_->view();
  widgets::OverlayStatus o;
  o.time_s = snap->time_s;
  o.requested_speed = runner_->speed();
  o.achieved_speed = runner_->realTimeFactor();
  o.paused = runner_->paused();
  // The runner pauses by itself too (a time limit, a failed step): the action follows it.
  if (pause_action_->isChecked() != o.paused) pause_action_->setChecked(o.paused);
  o.mode = modeLabel(v->mode);
  o.recording = v->recording;
  o.stored = v->recorded;
  if (!v->decision.note.empty()) o.notes << QString::fromStdString(v->decision.note);
  if (options_.perception == Perception::Sensed) {
    QString line = tr("perception: sensed (%1 pose)")
                       .arg(QString::fromLatin1(perceptionPoseName(options_.perception_pose)));
    if (snap->map) {
      line += tr(", map %1 cells").arg(static_cast<qulonglong>(snap->map->cells));
      if (view_->showMap() && !snap->map->patches.empty()) {
        line += tr(", height %1 (blue) to %2 m (red)")
                    .arg(snap->map->z_min, 0, 'f', 2)
                    .arg(snap->map->z_max, 0, 'f', 2);
      }
    }
    line += tr("   M map, R rays");
    o.notes << line;
  }
  if (!controller_note_.isEmpty()) o.notes << controller_note_;
  if (!configurator_note_.isEmpty()) o.notes << configurator_note_;
  view_->setOverlayStatus(o);
  emit refreshed(snap->time_s);
}

void MainWindow::refreshPanels() {
  const auto st = station().state();
  const auto v = session_->view();
  if (!st || !v) return;
  // The behavior panel shows what runs: the operator's edit, or the configurator's choice.
  behavior_->setBehavior(isAutonomous(v->mode) ? st->applied : st->commanded);
  // The drive panel's Command line: the follower's command while it drives, not the zero the
  // operator's keys send (5.3.1).
  if (st->status.following) {
    const control::VelocityCommand& c = st->status.command;
    drive_->showExternalCommand(tr("follower"), c.vx, c.vy, rad2deg(c.vrot));
  } else {
    drive_->clearExternalCommand();
  }
  if (st->time_s > last_telemetry_t_) {
    last_telemetry_t_ = st->time_s;
    telemetry_->addSample(widgets::TelemetryPanel::Group::Performance, st->time_s,
                          std::vector<double>(st->live_p.begin(), st->live_p.end()));
    telemetry_->addSample(widgets::TelemetryPanel::Group::Context, st->time_s,
                          std::vector<double>(st->live_z.begin(), st->live_z.end()));
    telemetry_->addSample(
        widgets::TelemetryPanel::Group::Behavior, st->time_s,
        std::vector<double>(st->applied.values.begin(), st->applied.values.end()));
  }
  scores_->setScores(toWidget(v->scores));
  // Finished runs: the final report of the latest, and each joins the past runs of the library.
  if (v->finished_runs.size() > runs_seen_) {
    for (size_t i = runs_seen_; i < v->finished_runs.size(); ++i) {
      past_runs_.push_back(toWidget(v->finished_runs[i]));
      past_app_runs_.push_back(v->finished_runs[i]);
    }
    runs_seen_ = v->finished_runs.size();
    scores_->setPastRuns(past_runs_);
    scores_->showFinalReport(past_runs_.back());
  }
  knowledge_->setSessionExperiences(static_cast<int>(v->recorded));
  // The ranking the configurator used for its latest decision (thesis 5.2).
  std::vector<widgets::CaseRankRow> ranking;
  for (const RankedCaseView& c : v->decision.ranking) {
    widgets::CaseRankRow row;
    row.case_id = c.case_id;
    row.s_c = c.s_c;
    row.s_a = c.s_a;
    row.s_z = c.s_z;
    row.counter = c.counter;
    row.behavior.assign(c.behavior.values.begin(), c.behavior.values.end());
    row.chosen = c.merged;
    ranking.push_back(row);
  }
  knowledge_->setCaseRanking(ranking);
  if (!v->slice.x.empty()) {
    const auto& pi = control::paramInfo()[v->slice.param];
    const auto& fi = adaptation::performanceInfo()[v->slice.feature];
    knowledge_->modelSlice()->setSlice(
        QString("%1 [%2]").arg(QString::fromStdString(pi.name), QString::fromStdString(pi.unit)),
        QString("%1 [%2]").arg(QString::fromStdString(fi.name), QString::fromStdString(fi.unit)),
        v->slice.x, v->slice.mean, v->slice.std);
    knowledge_->modelSlice()->setObservations(v->slice.observed_x, v->slice.observed_y);
  }
  if (st->last_experience) {
    widgets::ExperienceView e;
    e.b.assign(st->last_experience->b.values.begin(), st->last_experience->b.values.end());
    e.z.assign(st->last_experience->z.begin(), st->last_experience->z.end());
    e.p.assign(st->last_experience->p.begin(), st->last_experience->p.end());
    knowledge_->setLastExperience(e);
  }
  const bool failed = v->error_count > errors_seen_;
  if (failed) {
    const long long n = v->error_count - errors_seen_;
    errors_seen_ = v->error_count;
    // One dialog for what arrived since the last look, with the latest message.
    QString text = QString::fromStdString(v->error);
    if (n > 1) text += tr("\n\n(%1 errors since the last one shown)").arg(n);
    showError(tr("Station"), text);
  }
  // What the operator chose shows until the Session has it, or has refused it.
  if (pending_recording_ && (failed || *pending_recording_ == v->recording)) {
    pending_recording_.reset();
  }
  if (!pending_recording_ && knowledge_->isRecording() != v->recording) {
    knowledge_->setRecording(v->recording);
  }
  if (pending_mode_ && (failed || *pending_mode_ == v->mode)) pending_mode_.reset();
  if (!pending_mode_ && mode_ != v->mode) {
    mode_ = v->mode;
    behavior_->setReadOnly(isAutonomous(mode_));
    run_->setMode(toWidget(mode_));
  }
  if (v->recording && !pending_recording_ && !std::filesystem::exists(library_path_)) {
    // Experiences stored into a file that is no longer there would be lost with it.
    setRecording(false);
    showError(tr("Recording"),
              tr("The library file %1 is gone (moved or deleted): recording is off. The %2 "
                 "experiences stored this session went into that file.")
                  .arg(QString::fromStdString(library_path_))
                  .arg(v->recorded));
  }
  const std::string runnerError = runner_->lastError();
  if (!runnerError.empty() && runnerError != runner_error_seen_) {
    runner_error_seen_ = runnerError;
    showError(tr("Simulation stopped"),
              tr("The simulation stopped: %1").arg(QString::fromStdString(runnerError)));
  }
}

void MainWindow::saveSettings() {
  const std::unique_ptr<QSettings> settingsFile = openSettings();
  QSettings& settings = *settingsFile;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState(kLayoutVersion));
  settings.setValue("station/robot", next_robot_);
  settings.setValue("station/track", next_track_);
  settings.setValue("station/operator", QString::fromStdString(session_->view()->operator_name));
  settings.sync();
}

void MainWindow::closeEvent(QCloseEvent* e) {
  saveSettings();
  QMainWindow::closeEvent(e);
}

void MainWindow::keyPressEvent(QKeyEvent* e) {
  switch (e->key()) {
    case Qt::Key_F:
      view_->setCameraMode(widgets::CameraMode::Follow);
      break;
    case Qt::Key_O:
      view_->setCameraMode(widgets::CameraMode::Orbit);
      break;
    case Qt::Key_T:
      view_->setCameraMode(widgets::CameraMode::Top);
      break;
    default:
      QMainWindow::keyPressEvent(e);
  }
}

}  // namespace ebba::app
