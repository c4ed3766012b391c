#include "app/gui/main_window.h"

#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QKeyEvent>
#include <QMessageBox>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "adaptation/experience_csv.h"
#include "adaptation/features.h"
#include "app/station/autonomous_mode.h"
#include "app/station/experience_recorder.h"
#include "app/station/run_scorer.h"
#include "core/input_error.h"
#include "core/resources.h"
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

// Lives in the station thread: every member is touched only by posted commands and listeners;
// `view` is what the GUI may read (under the mutex).
struct StationExtras {
  std::string robot, library, operator_name;
  std::unique_ptr<ExperienceRecorder> recorder;
  bool recording = false;
  std::unique_ptr<AutonomousMode> cbr, model;
  std::unique_ptr<RunScorer> scorer;
  int mode = 0;
  adaptation::Prioritization prio = adaptation::Prioritization::preset("path_following");

  mutable std::mutex mutex;
  struct View {
    long long recorded = 0;
    RunScores scores;
    std::string mode = "manual";
    std::string note;
    std::array<double, 10> weights{};
    std::vector<widgets::CaseRankRow> ranking;
    // Model mode: predicted velocity_x with its std along t_cycle (thesis fig. 7.3).
    std::vector<double> slice_x, slice_mean, slice_std;
    std::string error;
  } view;

  void publish(Station& st) {
    std::lock_guard<std::mutex> lock(mutex);
    view.recorded = recorder ? recorder->stored() : 0;
    if (scorer) view.scores = scorer->scores();
    view.mode =
        mode == 0 ? "manual" : (mode == 1 ? "autonomous case-based" : "autonomous model-based");
    view.weights = prio.w;
    AutonomousMode* a = mode == 1 ? cbr.get() : (mode == 2 ? model.get() : nullptr);
    view.note = a ? a->lastNote() : "";
    view.ranking.clear();
    view.slice_x.clear();
    view.slice_mean.clear();
    view.slice_std.clear();
    if (a && a->model()) {
      try {
        adaptation::Context z = st.evaluation().contextAhead().toArray();
        for (double& v : z) v = std::isfinite(v) ? v : 0.0;
        const int param = static_cast<int>(control::Param::t_cycle);
        const auto& adaptable = a->model()->adaptable();
        if (std::find(adaptable.begin(), adaptable.end(), param) != adaptable.end()) {
          for (const auto& pt :
               a->model()->slice(param, 30, st.controller().appliedBehavior(), z)) {
            view.slice_x.push_back(pt.value);
            view.slice_mean.push_back(pt.prediction.mean[0]);
            view.slice_std.push_back(pt.prediction.std[0]);
          }
        }
      } catch (const std::exception& e) {
        view.error = e.what();
      }
    }
    if (a && a->caseBased()) {
      const control::VelocityCommand c = st.status().command;
      adaptation::Performance commanded;
      commanded.fill(std::nan(""));
      commanded[0] = c.vx;
      commanded[1] = c.vy;
      commanded[2] = c.vrot * 180.0 / M_PI;
      adaptation::Context z = st.evaluation().contextAhead().toArray();
      for (double& v : z) v = std::isfinite(v) ? v : 0.0;
      for (const auto& r : a->caseBased()->rank("walk", commanded, z, prio, 10)) {
        for (const auto& rc : r.ranking) {
          widgets::CaseRankRow row;
          row.case_id = rc.case_index;
          row.s_c = rc.s_c;
          row.s_a = rc.s_a;
          row.s_z = rc.s_z;
          row.counter = r.case_base->evaluation(rc.evaluation).counter;
          view.ranking.push_back(row);
        }
      }
    }
  }
};

namespace {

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

QStringList toList(const std::vector<std::string>& v) {
  QStringList l;
  for (const auto& s : v) l << QString::fromStdString(s);
  return l;
}

}  // namespace

MainWindow::MainWindow(const StationWindowOptions& options, QWidget* parent)
    : QMainWindow(parent), options_(options) {
  setObjectName("ebbaStationWindow");
  qRegisterMetaType<control::Behavior>();
  qRegisterMetaType<widgets::Weights>();
  station_ = std::make_unique<Station>(loadScenario(options_.robot, options_.track));
  runner_ = std::make_unique<StationRunner>(*station_);
  runner_->setSpeed(options_.speed);
  library_path_ = options_.library.empty()
                      ? defaultLibrary(station_->scenario().robot->name).toStdString()
                      : options_.library;
  extras_ = std::make_shared<StationExtras>();
  extras_->robot = station_->scenario().robot->name;
  extras_->library = library_path_;
  extras_->operator_name = options_.operator_name.empty() ? "operator" : options_.operator_name;
  extras_->scorer = std::make_unique<RunScorer>(*station_);
  auto extras = extras_;
  station_->addControlListener([extras](Station& st) {
    extras->scorer->sample(st);
    // Publish the GUI's view about ten times a second.
    if (static_cast<long long>(st.time() * 100.0) % 10 == 0) extras->publish(st);
  });
  station_->addExperienceListener([extras](Station&, const adaptation::Experience& e) {
    if (extras->recording && extras->recorder) extras->recorder->store(e);
  });

  setWindowTitle(QString("EBBA operator station - %1 on %2")
                     .arg(QString::fromStdString(station_->scenario().robot->name),
                          QString::fromStdString(station_->scenario().track->name)));
  view_ = new widgets::SceneView(this, options_.gl);
  view_->setObjectName("sceneView");
  setCentralWidget(view_);
  buildDocks();
  statusBar()->showMessage(
      tr("W/S A/D Q/E or arrows: drive   Space: stop   F/O/T: follow, orbit, top view   "
         "P: pause"));
  view_->setSnapshot(station_->snapshot());

  const std::unique_ptr<QSettings> settingsFile = openSettings();
  QSettings& settings = *settingsFile;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  // Past runs of this library (score board table).
  for (const QString& line :
       settings.value("runs/" + QString::fromStdString(library_path_)).toStringList()) {
    const QStringList f = line.split('|');
    if (f.size() != 11) continue;
    widgets::RunRecord r;
    r.date = f[0];
    r.operator_name = f[1];
    r.mode = f[2];
    r.track = f[3];
    r.scores.accuracy = f[4].toDouble();
    r.scores.efficiency = f[5].toDouble();
    r.scores.stability = f[6].toDouble();
    r.scores.failures = f[7].toInt();
    r.scores.completed = f[8].toDouble();
    r.scores.overall = f[9].toDouble();
    r.duration_s = f[10].toDouble();
    past_runs_.push_back(r);
  }
  scores_->setPastRuns(past_runs_);
  restoreState(settings.value("window/state").toByteArray());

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
}

void MainWindow::buildDocks() {
  auto dock = [this](QWidget* w, const QString& title, const QString& name, Qt::DockWidgetArea a) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    d->setWidget(w);
    addDockWidget(a, d);
    return d;
  };
  const auto& schema = station_->controller().schema();
  behavior_ = new widgets::BehaviorPanel(this);
  behavior_->setSchema(schema);
  behavior_->setPresetDirectory(QString::fromStdString(resourceRoot() + "/behaviors"));
  drive_ = new widgets::DriveControl(this);
  drive_->attachTo(view_);
  auto* left = new QWidget(this);
  auto* ll = new QVBoxLayout(left);
  ll->setContentsMargins(0, 0, 0, 0);
  ll->addWidget(behavior_, 1);
  ll->addWidget(drive_);
  dock(left, tr("Behavior"), "behaviorDock", Qt::LeftDockWidgetArea);

  run_ = new widgets::RunControl(this);
  run_->setRobots(toList(shippedRobots()), QString::fromStdString(options_.robot));
  run_->setTracks(toList(shippedTracks()), QString::fromStdString(options_.track));
  run_->setSpeed(options_.speed);
  dock(run_, tr("Run"), "runDock", Qt::RightDockWidgetArea);
  prio_ = new widgets::PrioritizationPanel(performanceSpecs(), this);
  QDockWidget* prioDock =
      dock(prio_, tr("Prioritization"), "prioritizationDock", Qt::RightDockWidgetArea);
  scores_ = new widgets::ScoreBoard(this);
  scores_->setOperatorName(QString::fromStdString(extras_->operator_name));
  QDockWidget* scoreDock = dock(scores_, tr("Score board"), "scoreDock", Qt::RightDockWidgetArea);
  knowledge_ = new widgets::KnowledgePanel(this);
  knowledge_->setFeatures(contextSpecs(), performanceSpecs());
  knowledge_->setLibraryPath(QString::fromStdString(library_path_));
  knowledge_->setOperatorName(QString::fromStdString(extras_->operator_name));
  QDockWidget* knowledgeDock =
      dock(knowledge_, tr("Knowledge"), "knowledgeDock", Qt::RightDockWidgetArea);
  // Score board, prioritization and knowledge share one column as tabs: the 3D view keeps room.
  tabifyDockWidget(scoreDock, prioDock);
  tabifyDockWidget(prioDock, knowledgeDock);
  scoreDock->raise();
  telemetry_ = new widgets::TelemetryPanel(this);
  telemetry_->setSeries(widgets::TelemetryPanel::Group::Performance, performanceSpecs());
  telemetry_->setSeries(widgets::TelemetryPanel::Group::Context, contextSpecs());
  telemetry_->setSeries(widgets::TelemetryPanel::Group::Behavior, behaviorSpecs(schema));
  dock(telemetry_, tr("Telemetry"), "telemetryDock", Qt::BottomDockWidgetArea);

  // User actions go through the Station's command queue.
  connect(behavior_, &widgets::BehaviorPanel::behaviorEdited, this,
          [this](const control::Behavior& b) {
            station_->post([b](Station& s) { s.setBehavior(b); });
          });
  connect(drive_, &widgets::DriveControl::velocityCommand, this,
          [this](double vx, double vy, double vrot) {
            station_->post([=](Station& s) {
              s.setFollowPath(false);
              s.setVelocity({vx, vy, vrot * M_PI / 180.0});
            });
          });
  connect(drive_, &widgets::DriveControl::stopRequested, this,
          [this] { station_->post([](Station& s) { s.stop(); }); });
  connect(run_, &widgets::RunControl::pauseToggled, this,
          [this](bool p) { runner_->setPaused(p); });
  connect(run_, &widgets::RunControl::stepRequested, this, [this] { runner_->singleStep(); });
  connect(run_, &widgets::RunControl::speedChanged, this,
          [this](double f) { runner_->setSpeed(f); });
  connect(run_, &widgets::RunControl::resetToPathRequested, this,
          [this] { station_->post([](Station& s) { s.resetToNearestPathPoint(); }); });
  connect(run_, &widgets::RunControl::followPathToggled, this,
          [this](bool on) { station_->post([on](Station& s) { s.setFollowPath(on); }); });
  connect(run_, &widgets::RunControl::modeChanged, this,
          [this](widgets::RunControl::Mode m) { setMode(static_cast<int>(m)); });
  connect(run_, &widgets::RunControl::learningToggled, this, [this](bool on) {
    auto ex = extras_;
    station_->post([ex, on](Station&) {
      if (ex->cbr) ex->cbr->setLearning(on);
      if (ex->model) ex->model->setLearning(on);
    });
  });
  auto restart = [this](const QString& robot, const QString& track) {
    QMessageBox::information(
        this, tr("Robot and track"),
        tr("Start the station again to use %1 on %2; the choice is kept.").arg(robot, track));
    QSettings s;
    s.setValue("station/robot", robot);
    s.setValue("station/track", track);
  };
  connect(run_, &widgets::RunControl::robotSelected, this, [this, restart](const QString& r) {
    restart(r, QString::fromStdString(options_.track));
  });
  connect(run_, &widgets::RunControl::trackSelected, this, [this, restart](const QString& t) {
    restart(QString::fromStdString(options_.robot), t);
  });
  connect(prio_, &widgets::PrioritizationPanel::prioritizationChanged, this,
          [this](const widgets::Weights& w) {
            auto ex = extras_;
            station_->post([ex, w](Station&) {
              ex->prio.name = "custom";
              ex->prio.w = w;
              if (ex->cbr) ex->cbr->setPrioritization(ex->prio);
              if (ex->model) ex->model->setPrioritization(ex->prio);
            });
          });
  connect(knowledge_, &widgets::KnowledgePanel::recordingToggled, this,
          [this](bool on) { setRecording(on); });
  connect(knowledge_, &widgets::KnowledgePanel::operatorNameChanged, this,
          [this](const QString& n) {
            auto ex = extras_;
            const std::string name = n.toStdString();
            scores_->setOperatorName(n);
            station_->post([ex, name](Station&) {
              ex->operator_name = name;
              ex->recorder.reset();  // a new operator is a new recording session
            });
          });
  connect(knowledge_, &widgets::KnowledgePanel::exportRequested, this, [this](const QString& f) {
    try {
      auto lib = ExperienceRecorder::openOrCreate(library_path_, extras_->robot);
      adaptation::ExperienceFilter filter;
      filter.setup = "sim";
      const auto n = adaptation::exportExperienceCsv(lib, filter, f.toStdString());
      statusBar()->showMessage(tr("exported %1 experiences to %2").arg(n).arg(f), 5000);
    } catch (const std::exception& e) {
      QMessageBox::warning(this, tr("Export"), QString::fromStdString(e.what()));
    }
  });
  connect(knowledge_, &widgets::KnowledgePanel::mergeRequested, this, [this](const QString& f) {
    try {
      auto lib = ExperienceRecorder::openOrCreate(library_path_, extras_->robot);
      const auto n = lib.mergeFrom(f.toStdString());
      statusBar()->showMessage(tr("merged %1 experiences from %2").arg(n).arg(f), 5000);
    } catch (const std::exception& e) {
      QMessageBox::warning(this, tr("Merge"), QString::fromStdString(e.what()));
    }
  });
}

void MainWindow::setRecording(bool on) {
  auto ex = extras_;
  station_->post([ex, on](Station& st) {
    try {
      if (on && !ex->recorder) {
        RecorderOptions ro;
        ro.library = ex->library;
        ro.operator_name = ex->operator_name;
        ex->recorder = std::make_unique<ExperienceRecorder>(ex->robot, ro);
      }
      ex->recording = on;
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(ex->mutex);
      ex->view.error = e.what();
      ex->recording = false;
    }
    ex->publish(st);
  });
}

void MainWindow::setMode(int mode) {
  mode_ = mode;
  behavior_->setReadOnly(mode != 0);
  run_->setMode(static_cast<widgets::RunControl::Mode>(mode));
  auto ex = extras_;
  station_->post([ex, mode](Station& st) {
    try {
      if (mode != 0) {
        std::unique_ptr<AutonomousMode>& slot = mode == 1 ? ex->cbr : ex->model;
        if (!slot) {
          auto lib = ExperienceRecorder::openOrCreate(ex->library, ex->robot);
          AutonomousOptions o;
          o.kind = mode == 1 ? ConfiguratorKind::CaseBased : ConfiguratorKind::ModelBased;
          slot = std::make_unique<AutonomousMode>(st, lib, o);
          slot->setPrioritization(ex->prio);
        }
      }
      if (ex->cbr) ex->cbr->setEnabled(mode == 1);
      if (ex->model) ex->model->setEnabled(mode == 2);
      ex->mode = mode;
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(ex->mutex);
      ex->view.error = e.what();
    }
    ex->publish(st);
  });
}

std::unique_ptr<QSettings> MainWindow::openSettings() const {
  // The user's settings, or a test's own file.
  if (options_.settings_file.empty()) return std::make_unique<QSettings>();
  return std::make_unique<QSettings>(QString::fromStdString(options_.settings_file),
                                     QSettings::IniFormat);
}

long long MainWindow::experiencesRecorded() const {
  std::lock_guard<std::mutex> lock(extras_->mutex);
  return extras_->view.recorded;
}

std::string MainWindow::modeName() const {
  std::lock_guard<std::mutex> lock(extras_->mutex);
  return extras_->view.mode;
}

std::array<double, 10> MainWindow::configuratorWeights() const {
  std::lock_guard<std::mutex> lock(extras_->mutex);
  return extras_->view.weights;
}

void MainWindow::refresh() {
  auto snap = station_->snapshot();
  view_->setSnapshot(snap);
  view_->setOverlayText(QString("t = %1 s   real-time factor %2   %3   mode: %4")
                            .arg(snap->time_s, 0, 'f', 2)
                            .arg(runner_->realTimeFactor(), 0, 'f', 2)
                            .arg(runner_->paused() ? "PAUSED" : "running")
                            .arg(QString::fromStdString(modeName())));
  emit refreshed(snap->time_s);
}

void MainWindow::refreshPanels() {
  const auto st = station_->state();
  if (!st) return;
  // The behavior panel shows what runs: the operator's edit, or the configurator's choice.
  behavior_->setBehavior(mode_ == 0 ? st->commanded : st->applied);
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
  StationExtras::View v;
  {
    std::lock_guard<std::mutex> lock(extras_->mutex);
    v = extras_->view;
    extras_->view.error.clear();
  }
  widgets::ScoreValues sv;
  sv.accuracy = v.scores.accuracy / 100.0;
  sv.efficiency = v.scores.efficiency / 100.0;
  sv.stability = v.scores.stability / 100.0;
  sv.completed = v.scores.completed ? 1.0 : v.scores.progress;
  sv.overall = v.scores.overall / 100.0;
  sv.failures = v.scores.failures;
  scores_->setScores(sv);
  // The track is done: the final report, and the run joins the past runs of this library.
  if (st->status.path_done && !reported_) {
    reported_ = true;
    widgets::RunRecord r;
    r.date = QDateTime::currentDateTime().toString(Qt::ISODate);
    r.operator_name = QString::fromStdString(extras_->operator_name);
    r.mode = QString::fromStdString(modeName());
    r.track = QString::fromStdString(station_->scenario().track->name);
    r.scores = sv;
    r.duration_s = st->time_s;
    past_runs_.push_back(r);
    scores_->setPastRuns(past_runs_);
    scores_->showFinalReport(r);
    const std::unique_ptr<QSettings> settingsFile = openSettings();
    QSettings& settings = *settingsFile;
    QStringList runs =
        settings.value("runs/" + QString::fromStdString(library_path_)).toStringList();
    runs << QStringList{r.date,
                        r.operator_name,
                        r.mode,
                        r.track,
                        QString::number(sv.accuracy),
                        QString::number(sv.efficiency),
                        QString::number(sv.stability),
                        QString::number(sv.failures),
                        QString::number(sv.completed),
                        QString::number(sv.overall),
                        QString::number(r.duration_s)}
                .join('|');
    settings.setValue("runs/" + QString::fromStdString(library_path_), runs);
  } else if (!st->status.path_done) {
    reported_ = false;
  }
  knowledge_->setSessionExperiences(static_cast<int>(v.recorded));
  knowledge_->setCaseRanking(v.ranking);
  if (!v.slice_x.empty()) {
    knowledge_->modelSlice()->setSlice("t_cycle [s]", "velocity_x [m/s]", v.slice_x, v.slice_mean,
                                       v.slice_std);
  }
  if (st->last_experience) {
    widgets::ExperienceView e;
    e.b.assign(st->last_experience->b.values.begin(), st->last_experience->b.values.end());
    e.z.assign(st->last_experience->z.begin(), st->last_experience->z.end());
    e.p.assign(st->last_experience->p.begin(), st->last_experience->p.end());
    knowledge_->setLastExperience(e);
  }
  if (!v.error.empty()) statusBar()->showMessage(QString::fromStdString(v.error), 8000);
  const std::string runnerError = runner_->lastError();
  if (!runnerError.empty()) {
    statusBar()->showMessage(tr("simulation stopped: %1").arg(QString::fromStdString(runnerError)));
  }
}

void MainWindow::saveSettings() {
  const std::unique_ptr<QSettings> settingsFile = openSettings();
  QSettings& settings = *settingsFile;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  settings.setValue("station/robot", QString::fromStdString(options_.robot));
  settings.setValue("station/track", QString::fromStdString(options_.track));
  settings.setValue("station/operator", QString::fromStdString(extras_->operator_name));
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
    case Qt::Key_P:
      runner_->setPaused(!runner_->paused());
      break;
    default:
      QMainWindow::keyPressEvent(e);
  }
}

}  // namespace ebba::app
