// The station window's trust and control surface (under xvfb-run): a library that cannot be
// used is refused with a dialog, errors are shown once, pause and step from the menu, the key
// and the run control's button agree, a restarted run starts at the track's start, an
// autonomous mode follows the path, and SIGTERM ends ebba-station cleanly with every
// experience kept.
#include <gtest/gtest.h>
#include <signal.h>

#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QSettings>
#include <QTest>
#include <QToolButton>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <memory>
#include <tuple>

#include "adaptation/knowledge_base.h"
#include "app/gui/main_window.h"
#include "app/station/experience_recorder.h"
#include "core/resources.h"
#include "widgets/behavior_panel.h"
#include "widgets/knowledge_panel.h"
#include "widgets/run_control.h"
#include "widgets/scene_view.h"

#include "gui_wait.h"
#include "station_options.h"

using namespace ebba;
using ebba::app::MainWindow;
using ebba::app::StationWindowOptions;
namespace fs = std::filesystem;

namespace {

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() / name).string();
}

void removeLibrary(const std::string& path) {
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(path + ext);
}

StationWindowOptions options(const std::string& tag) {
  return freshStationOptions("ebba_menu_" + tag);
}

// The visible message boxes (the station's dialogs are top-level windows of their own).
std::vector<QMessageBox*> visibleDialogs() {
  std::vector<QMessageBox*> v;
  for (QWidget* w : QApplication::topLevelWidgets()) {
    if (auto* b = qobject_cast<QMessageBox*>(w); b && b->isVisible()) v.push_back(b);
  }
  return v;
}

QString dialogText(QMessageBox* b) {
  return b->text() + "\n" + b->informativeText();
}

QMenu* menuNamed(MainWindow& w, const QString& title) {
  for (QAction* a : w.menuBar()->actions()) {
    if (a->menu() && a->text().remove('&') == title) return a->menu();
  }
  return nullptr;
}

long long simExperiences(const adaptation::BehaviorLibrary& lib, const std::string& op = "") {
  adaptation::ExperienceFilter f;
  f.setup = "sim";
  f.operator_name = op;
  return lib.experienceCount(f);
}

bool showAndActivate(MainWindow& w) {
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return false;
  w.activateWindow();
  return QTest::qWaitForWindowActive(&w);
}

double snapshotTime(MainWindow& w) {
  return w.station().snapshot()->time_s;
}

// Pauses and waits until the simulation has come to rest (the snapshot stops changing).
bool pauseAndSettle(MainWindow& w) {
  w.setPaused(true);
  if (!waitUntil([&] { return w.runner().paused(); })) return false;
  double t = -1.0;
  return waitUntil([&] {
    const double now = snapshotTime(w);
    const bool still = now == t;
    t = now;
    QTest::qWait(100);
    return still;
  });
}

}  // namespace

// --- the library is checked before anything is recorded ------------------------------------

TEST(StationLibrary, AMissingFolderIsRefusedWithADialogNamingTheFile) {
  StationWindowOptions o = options("nofolder");
  o.library = "/nonexistent/dir/x.ebba";
  MainWindow w(o);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  EXPECT_FALSE(w.canRecord());
  EXPECT_NE(w.libraryError().find("/nonexistent/dir/x.ebba"), std::string::npos);
  ASSERT_TRUE(waitUntil([] { return !visibleDialogs().empty(); }, 5000));
  const auto dialogs = visibleDialogs();
  ASSERT_EQ(dialogs.size(), 1u);
  EXPECT_TRUE(dialogText(dialogs[0]).contains("/nonexistent/dir/x.ebba"))
      << dialogText(dialogs[0]).toStdString();
  EXPECT_FALSE(dialogs[0]->isModal());  // the station (and this test) keep running
  // Nothing can be stored: the record toggle is off, disabled, and says why.
  QPushButton* record = w.knowledgePanel()->recordButton();
  EXPECT_FALSE(record->isEnabled());
  EXPECT_TRUE(record->toolTip().contains("Nothing can be recorded"))
      << record->toolTip().toStdString();
  EXPECT_TRUE(record->toolTip().contains("/nonexistent/dir")) << record->toolTip().toStdString();
  w.setRecording(true);
  EXPECT_FALSE(w.knowledgePanel()->isRecording());
  EXPECT_FALSE(w.session().view()->recording);
  EXPECT_FALSE(fs::exists("/nonexistent/dir/x.ebba"));
}

TEST(StationLibrary, AnotherRobotsLibraryIsRefused) {
  StationWindowOptions o = options("otherrobot");
  ebba::app::ExperienceRecorder::openOrCreate(o.library, "hexapod");  // a hexapod library
  o.robot = "quadruped";
  MainWindow w(o);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  EXPECT_FALSE(w.canRecord());
  ASSERT_TRUE(waitUntil([] { return !visibleDialogs().empty(); }, 5000));
  const QString text = dialogText(visibleDialogs()[0]);
  EXPECT_TRUE(text.contains(QString::fromStdString(o.library))) << text.toStdString();
  EXPECT_TRUE(text.contains("hexapod")) << text.toStdString();
  EXPECT_TRUE(text.contains("quadruped")) << text.toStdString();
  EXPECT_FALSE(w.knowledgePanel()->recordButton()->isEnabled());
  // An autonomous mode needs the library too: refused, the station stays manual.
  emit w.runControl()->modeChanged(widgets::RunControl::Mode::AutonomousCaseBased);
  EXPECT_EQ(w.runControl()->mode(), widgets::RunControl::Mode::Manual);
  QTest::qWait(300);
  EXPECT_EQ(w.session().view()->mode, app::Mode::Manual);
  EXPECT_GE(w.errorsShown(), 2);
  EXPECT_EQ(visibleDialogs().size(), 1u);  // the open dialog shows the latest error
  EXPECT_TRUE(dialogText(visibleDialogs()[0]).contains("needs a behavior library"));
  // The hexapod's library is untouched: still the hexapod's, without experiences.
  const auto lib = adaptation::BehaviorLibrary::open(o.library, "hexapod");
  EXPECT_EQ(simExperiences(lib), 0);
}

TEST(StationLibrary, AGoodLibraryCanRecord) {
  MainWindow w(options("good"));
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  EXPECT_TRUE(w.canRecord()) << w.libraryError();
  EXPECT_TRUE(w.knowledgePanel()->recordButton()->isEnabled());
  QTest::qWait(200);
  EXPECT_TRUE(visibleDialogs().empty());
  w.knowledgePanel()->recordButton()->click();
  ASSERT_TRUE(waitUntil([&] { return w.session().view()->recording; }));
  EXPECT_TRUE(w.knowledgePanel()->isRecording());
}

// --- the robot shown is the robot loaded; a robot folder can be opened -----------------------

namespace {

// A copy of the shipped quadruped's folder under another name: a robot folder of one's own.
std::string copyOfTheQuadruped(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"robot.yaml", "robot.urdf"}) {
    fs::copy_file(fs::path(resourceRoot()) / "robots" / "quadruped" / f, dir / f);
  }
  return dir.string();
}

}  // namespace

TEST(StationRobot, ARobotFolderIsShownAsTheRobotThatRuns) {
  StationWindowOptions o = options("robotfolder");
  o.robot = copyOfTheQuadruped("ebba_menu_my_quadruped");
  MainWindow w(o);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QComboBox* combo = w.runControl()->robotCombo();
  EXPECT_EQ(combo->currentText().toStdString(), "ebba_menu_my_quadruped (folder)");
  EXPECT_EQ(w.runControl()->robot().toStdString(), o.robot);
  EXPECT_GE(combo->findData("hexapod"), 0);  // the shipped robots stay selectable
  EXPECT_TRUE(w.windowTitle().contains("quadruped")) << w.windowTitle().toStdString();
  EXPECT_EQ(w.station().simulation().robot().description().legs.size(), 4u);
  fs::remove_all(o.robot);
}

TEST(StationRobot, OpenRobotFolderChecksTheFolderAndKeepsTheChoice) {
  const StationWindowOptions o = options("openrobot");
  const fs::path bad = fs::temp_directory_path() / "ebba_menu_bad_robot";
  fs::remove_all(bad);
  fs::create_directories(bad);
  const std::string good = copyOfTheQuadruped("ebba_menu_opened_quadruped");
  {
    MainWindow w(o);
    w.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
    ASSERT_NE(w.openRobotAction(), nullptr);
    EXPECT_TRUE(w.openRobotAction()->isEnabled());
    // A folder without robot.yaml, then one whose robot.yaml is broken: refused, and the
    // dialog names the file; the choice stays the robot that runs.
    EXPECT_FALSE(w.openRobotFolder(QString::fromStdString(bad.string())));
    ASSERT_TRUE(waitUntil([] { return !visibleDialogs().empty(); }, 5000));
    EXPECT_TRUE(dialogText(visibleDialogs()[0]).contains("robot.yaml"))
        << dialogText(visibleDialogs()[0]).toStdString();
    std::ofstream(bad / "robot.yaml") << "name: broken\nurdf: [\n";
    const int shown = w.errorsShown();
    EXPECT_FALSE(w.openRobotFolder(QString::fromStdString(bad.string())));
    EXPECT_GT(w.errorsShown(), shown);
    EXPECT_EQ(w.nextRobot().toStdString(), "hexapod");
    EXPECT_EQ(w.runControl()->robot().toStdString(), "hexapod");
    // A good folder: listed, selected, kept for the next start.
    EXPECT_TRUE(w.openRobotFolder(QString::fromStdString(good)));
    EXPECT_EQ(w.nextRobot().toStdString(), good);
    EXPECT_EQ(w.runControl()->robot().toStdString(), good);
    EXPECT_EQ(w.runControl()->robotCombo()->currentText().toStdString(),
              "ebba_menu_opened_quadruped (folder)");
    // A track chosen afterwards keeps the robot chosen before it.
    emit w.runControl()->trackSelected("drc");
    EXPECT_EQ(w.nextTrack().toStdString(), "drc");
    EXPECT_EQ(w.nextRobot().toStdString(), good);
    w.close();  // saves the settings
  }
  // What was chosen is what the next start reads (not the robot and track that ran).
  QSettings s(QString::fromStdString(o.settings_file), QSettings::IniFormat);
  EXPECT_EQ(s.value("station/robot").toString().toStdString(), good);
  EXPECT_EQ(s.value("station/track").toString().toStdString(), "drc");
  fs::remove_all(bad);
  fs::remove_all(good);
}

TEST(StationLibrary, ErrorsInARowShowOneDialog) {
  MainWindow w(options("errors"));
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  // Three failing commands (an empty operator name is refused by the Session).
  for (int i = 0; i < 3; ++i) w.session().post(app::command::SetOperator{""});
  ASSERT_TRUE(waitUntil([&] { return w.session().view()->error_count >= 3; }));
  ASSERT_TRUE(waitUntil([] { return !visibleDialogs().empty(); }, 5000));
  QTest::qWait(300);
  const auto dialogs = visibleDialogs();
  ASSERT_EQ(dialogs.size(), 1u);
  EXPECT_TRUE(dialogText(dialogs[0]).contains("operator")) << dialogText(dialogs[0]).toStdString();
  // A new error later, while it is open, updates it rather than opening another.
  const int shown = w.errorsShown();
  w.session().post(app::command::SetSliceAxes{99, 0});
  ASSERT_TRUE(waitUntil([&] { return w.errorsShown() > shown; }));
  EXPECT_EQ(visibleDialogs().size(), 1u);
  EXPECT_TRUE(visibleDialogs()[0]->text().contains("no behavior parameter 99"));
  // Closed, the next error opens a dialog again.
  visibleDialogs()[0]->accept();
  ASSERT_TRUE(waitUntil([] { return visibleDialogs().empty(); }, 5000));
  w.session().post(app::command::SetOperator{""});
  ASSERT_TRUE(waitUntil([] { return visibleDialogs().size() == 1; }, 5000));
}

// --- pause, step, restart and the menus ----------------------------------------------------

TEST(StationMenu, PauseKeyButtonAndMenuAgree) {
  MainWindow w(options("pause"));
  ASSERT_TRUE(showAndActivate(w));
  QAction* pause = w.pauseAction();
  auto* button = w.runControl()->findChild<QToolButton*>("runPause");
  ASSERT_NE(button, nullptr);
  QMenu* sim = menuNamed(w, "Simulation");
  ASSERT_NE(sim, nullptr);
  ASSERT_TRUE(sim->actions().contains(pause));
  auto agree = [&](bool paused) {
    return pause->isChecked() == paused && w.runner().paused() == paused &&
           w.runControl()->isPaused() == paused && button->isChecked() == paused;
  };
  ASSERT_TRUE(agree(false));
  QTest::keyClick(&w, Qt::Key_P);  // the key
  EXPECT_TRUE(agree(true));
  button->click();  // the run control's button
  EXPECT_TRUE(agree(false));
  pause->trigger();  // the menu
  EXPECT_TRUE(agree(true));
  QTest::keyClick(&w, Qt::Key_P);
  EXPECT_TRUE(agree(false));
  // Typing is not a shortcut: "p" in the operator's name, "." in a number.
  QLineEdit* name = w.knowledgePanel()->operatorEdit();
  name->setFocus();
  ASSERT_TRUE(waitUntil([&] { return name->hasFocus(); }, 5000));
  QTest::keyClicks(name, "pp");
  EXPECT_TRUE(name->text().endsWith("pp")) << name->text().toStdString();
  EXPECT_TRUE(agree(false));
  auto* spin = w.behaviorPanel()->findChild<QDoubleSpinBox*>();
  ASSERT_NE(spin, nullptr);
  spin->setFocus();
  ASSERT_TRUE(waitUntil([&] { return spin->hasFocus(); }, 5000));
  const double before = snapshotTime(w);
  w.setPaused(true);
  ASSERT_TRUE(waitUntil([&] { return w.runner().paused(); }));
  QTest::qWait(100);
  const double pausedAt = snapshotTime(w);
  spin->selectAll();
  QTest::keyClicks(spin, "2.5");
  QTest::qWait(200);
  EXPECT_EQ(snapshotTime(w), pausedAt) << "'.' in a spin box stepped the simulation";
  EXPECT_GE(pausedAt, before);
  w.setFocus();
  w.setPaused(false);
  ASSERT_TRUE(agree(false));
  // The runner pausing by itself (a time limit) shows in all three.
  const double t = snapshotTime(w) + 0.2;
  w.runner().pauseAt(t);
  ASSERT_TRUE(waitUntil([&] { return agree(true); }));
  EXPECT_GE(w.station().time(), t - 1e-9);
  // The overlay says so, with the time to the millisecond.
  ASSERT_TRUE(
      waitUntil([&] { return w.sceneView()->overlayLines().join(' ').contains("PAUSED"); }));
  EXPECT_FALSE(w.sceneView()->overlayLines().join(' ').contains("achieved"));
}

TEST(StationMenu, StepTenMillisecondsAndOneCycle) {
  MainWindow w(options("step"));
  ASSERT_TRUE(showAndActivate(w));
  ASSERT_TRUE(waitUntil([&] { return snapshotTime(w) > 0.2; }));
  ASSERT_TRUE(pauseAndSettle(w));
  const double t0 = snapshotTime(w);
  w.step10msAction()->trigger();
  ASSERT_TRUE(waitUntil([&] { return snapshotTime(w) > t0; }));
  QTest::qWait(200);
  EXPECT_NEAR(snapshotTime(w), t0 + 0.010, 1e-9);
  EXPECT_TRUE(w.runner().paused());
  // The key "." does the same.
  const double t1 = snapshotTime(w);
  QTest::keyClick(&w, Qt::Key_Period);
  ASSERT_TRUE(waitUntil([&] { return snapshotTime(w) > t1; }));
  QTest::qWait(200);
  EXPECT_NEAR(snapshotTime(w), t1 + 0.010, 1e-9);
  // One gait cycle: t_cycle of the behavior that runs (to the physics step).
  const double cycle = w.station().state()->applied[control::Param::t_cycle];
  const double dt = w.station().simulation().world().params().step_s;
  const double t2 = snapshotTime(w);
  QTest::keyClick(&w, Qt::Key_Comma);
  ASSERT_TRUE(waitUntil([&] { return snapshotTime(w) > t2 + cycle - dt; }));
  QTest::qWait(200);
  EXPECT_NEAR(snapshotTime(w), t2 + cycle, dt / 2 + 1e-9);
  EXPECT_TRUE(w.runner().paused());
  // Running, a step pauses first.
  w.setPaused(false);
  ASSERT_TRUE(waitUntil([&] { return snapshotTime(w) > t2 + cycle + 0.1; }));
  w.step10msAction()->trigger();
  EXPECT_TRUE(w.pauseAction()->isChecked());
  EXPECT_TRUE(w.runner().paused());
}

TEST(StationMenu, RestartRunPutsTheRobotBackAtTheStart) {
  MainWindow w(options("restart"));
  ASSERT_TRUE(showAndActivate(w));
  w.setFollowPath(true);
  ASSERT_TRUE(
      waitUntil([&] { return w.station().state()->status.base.position.x() > 0.3; }, 180000));
  ASSERT_TRUE(waitUntil([&] { return w.session().view()->scores.progress > 0.0; }));
  const long long run = w.session().view()->run_index;
  const auto& start = w.station().scenario().track->start;
  w.restartRunAction()->trigger();
  // The robot and the scores right after the restart: commands run in order at a step
  // boundary, so this one runs just after it. (Polling the published state could miss that
  // moment on a busy machine: still following the path, the robot sets off at once.)
  struct AtRestart {
    Eigen::Vector3d position;
    double progress;
    bool path_done;
  };
  auto atRestart = std::make_shared<std::promise<AtRestart>>();
  std::future<AtRestart> restarted = atRestart->get_future();
  app::Session* session = &w.session();
  w.station().post([atRestart, session](app::Station& st) {
    atRestart->set_value(
        {st.status().base.position, session->scorer().scores().progress, st.status().path_done});
  });
  ASSERT_TRUE(waitUntil(
      [&] { return restarted.wait_for(std::chrono::seconds(0)) == std::future_status::ready; }));
  const AtRestart r = restarted.get();
  EXPECT_LT(std::hypot(r.position.x() - start.x, r.position.y() - start.y), 0.05)
      << r.position.transpose();
  // A new run from the start: scored from zero; the one before was closed and kept.
  EXPECT_LT(r.progress, 0.02);
  EXPECT_FALSE(r.path_done);
  ASSERT_TRUE(waitUntil([&] { return w.session().view()->run_index == run + 1; }));
  ASSERT_EQ(w.session().view()->finished_runs.size(), 1u);
  EXPECT_GT(w.session().view()->finished_runs[0].scores.progress, 0.0);
  // Still following: the robot sets off along the path again.
  ASSERT_TRUE(waitUntil(
      [&] { return w.station().state()->status.base.position.x() > start.x + 0.1; }, 180000));
  // Restart while paused shows at once.
  ASSERT_TRUE(pauseAndSettle(w));
  w.restartRunAction()->trigger();
  ASSERT_TRUE(waitUntil([&] {
    const auto p = w.station().state()->status.base.position;
    return std::hypot(p.x() - start.x, p.y() - start.y) < 0.05;
  }));
  EXPECT_TRUE(w.runner().paused());
}

TEST(StationMenu, MenusHoldQuitTheSimulationAndTheDocks) {
  const StationWindowOptions o = options("menus");
  MainWindow w(o);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QMenu* file = menuNamed(w, "File");
  QMenu* sim = menuNamed(w, "Simulation");
  QMenu* view = menuNamed(w, "View");
  ASSERT_TRUE(file && sim && view);
  EXPECT_TRUE(file->actions().contains(w.quitAction()));
  EXPECT_EQ(w.quitAction()->shortcut(), QKeySequence(QKeySequence::Quit));
  for (QAction* a :
       {w.pauseAction(), w.step10msAction(), w.stepCycleAction(), w.restartRunAction()}) {
    EXPECT_TRUE(sim->actions().contains(a)) << a->text().toStdString();
    EXPECT_FALSE(a->shortcut().isEmpty()) << a->text().toStdString();
  }
  // Every dock can be shown and hidden from the View menu.
  const auto docks = w.findChildren<QDockWidget*>();
  ASSERT_EQ(docks.size(), 6);
  for (QDockWidget* d : docks) {
    EXPECT_TRUE(view->actions().contains(d->toggleViewAction())) << d->objectName().toStdString();
  }
  QDockWidget* telemetry = w.findChild<QDockWidget*>("telemetryDock");
  ASSERT_TRUE(telemetry->isVisible());
  telemetry->toggleViewAction()->trigger();
  EXPECT_FALSE(telemetry->isVisible());
  // Quit closes the window (and saves the layout).
  w.quitAction()->trigger();
  EXPECT_FALSE(w.isVisible());
  EXPECT_TRUE(fs::exists(o.settings_file));
}

// --- an autonomous mode drives along the path ----------------------------------------------

TEST(StationMode, ChoosingAnAutonomousModeFollowsThePath) {
  MainWindow w(options("auto"));
  ASSERT_TRUE(showAndActivate(w));
  ASSERT_FALSE(w.station().state()->status.following);
  w.runControl()->setMode(widgets::RunControl::Mode::AutonomousCaseBased);
  emit w.runControl()->modeChanged(widgets::RunControl::Mode::AutonomousCaseBased);
  ASSERT_TRUE(waitUntil([&] { return w.session().view()->mode == app::Mode::CaseBased; }));
  ASSERT_TRUE(waitUntil([&] { return w.station().state()->status.following; }));
  // The configurator drives along the path: the robot gets along it (the path leaves the
  // start along +x).
  ASSERT_TRUE(waitUntil([&] { return w.session().view()->scores.progress > 0.05; }, 180000))
      << "progress " << w.session().view()->scores.progress;
  EXPECT_GT(w.station().state()->status.base.position.x(), 0.15);
  EXPECT_TRUE(visibleDialogs().empty());
}

TEST(StationMode, StartingInAnAutonomousModeFollowsThePathFromTheStart) {
  StationWindowOptions o = options("automode");
  o.mode = app::Mode::CaseBased;
  MainWindow w(o);
  ASSERT_TRUE(showAndActivate(w));
  EXPECT_EQ(w.session().view()->mode, app::Mode::CaseBased);
  EXPECT_EQ(w.runControl()->mode(), widgets::RunControl::Mode::AutonomousCaseBased);
  EXPECT_TRUE(w.behaviorPanel()->isReadOnly());
  ASSERT_TRUE(waitUntil([&] { return w.station().state()->status.following; }));
  ASSERT_TRUE(waitUntil([&] { return w.session().view()->scores.progress > 0.02; }, 180000));
  // No manual run before it: the mode was the Session's from the first step.
  EXPECT_TRUE(w.session().view()->finished_runs.empty());
}

TEST(StationMode, StartingAutonomousWithoutALibraryStaysManualAndSaysWhy) {
  StationWindowOptions o = options("automode_nolib");
  o.library = "/nonexistent/dir/x.ebba";
  o.mode = app::Mode::ModelBased;
  MainWindow w(o);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_TRUE(waitUntil([&] { return w.errorsShown() >= 2; }, 5000));
  EXPECT_EQ(w.session().view()->mode, app::Mode::Manual);
  EXPECT_EQ(w.runControl()->mode(), widgets::RunControl::Mode::Manual);
  EXPECT_FALSE(w.station().state()->status.following);
  ASSERT_EQ(visibleDialogs().size(), 1u);
  EXPECT_TRUE(dialogText(visibleDialogs()[0]).contains("model-based mode needs a behavior library"))
      << dialogText(visibleDialogs()[0]).toStdString();
}

// --- SIGTERM ends ebba-station cleanly -----------------------------------------------------

TEST(StationSignals, SigtermWhileRecordingKeepsEveryExperience) {
  const std::string library = tempPath("ebba_menu_sigterm.ebba");
  removeLibrary(library);
  const fs::path config = fs::temp_directory_path() / "ebba_menu_sigterm_config";
  fs::remove_all(config);
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("EBBA_NO_GL", "1");  // the 3D view is not what this is about
  env.insert("XDG_CONFIG_HOME", QString::fromStdString(config.string()));  // not the user's
  p.setProcessEnvironment(env);
  p.start(EBBA_STATION,
          {"--robot", "hexapod", "--track", "flat", "--library", QString::fromStdString(library),
           "--record", "--follow-path", "--speed", "0", "--operator", "sigterm"});
  ASSERT_TRUE(p.waitForStarted(10000));
  // Wait until experiences are stored (the library is WAL: reading does not disturb it).
  long long seen = 0;
  ASSERT_TRUE(waitUntil(
      [&] {
        if (p.state() != QProcess::Running) return true;
        if (!fs::exists(library)) return false;
        try {
          seen = simExperiences(adaptation::BehaviorLibrary::open(library, "hexapod"));
        } catch (const std::exception&) {
          return false;  // still being created
        }
        QTest::qWait(300);
        return seen >= 3;
      },
      240000));
  ASSERT_EQ(p.state(), QProcess::Running) << p.readAllStandardError().toStdString();
  ASSERT_EQ(::kill(static_cast<pid_t>(p.processId()), SIGTERM), 0);
  ASSERT_TRUE(p.waitForFinished(60000));
  const std::string err = p.readAllStandardError().toStdString();
  EXPECT_EQ(p.exitStatus(), QProcess::NormalExit) << err;
  EXPECT_EQ(p.exitCode(), 0) << err;
  EXPECT_NE(err.find("SIGTERM: closing"), std::string::npos) << err;
  // Every experience seen before the signal is there, and the file opens as a library.
  const auto lib = adaptation::BehaviorLibrary::open(library, "hexapod");
  EXPECT_GE(simExperiences(lib, "sigterm"), seen);
  EXPECT_GT(seen, 0);
  // The window's close path ran: the run so far joined the history, the settings were saved.
  ASSERT_EQ(lib.runs().size(), 1u);
  EXPECT_EQ(lib.runs()[0].operator_name, "sigterm");
  EXPECT_GT(lib.runs()[0].progress, 0.0);
  EXPECT_TRUE(fs::exists(config / "EBBA" / "ebba-station.conf"));
  // No write-ahead log left behind: the library was closed.
  EXPECT_FALSE(fs::exists(library + "-wal") && fs::file_size(library + "-wal") > 0);
}

TEST(StationLibrary, ALibraryFileThatDisappearsStopsTheRecording) {
  MainWindow w(options("vanish"));
  ASSERT_TRUE(showAndActivate(w));
  w.setRecording(true);
  w.setFollowPath(true);
  ASSERT_TRUE(waitUntil([&] { return w.experiencesRecorded() > 0; }, 180000));
  removeLibrary(w.libraryPath());
  ASSERT_TRUE(waitUntil([&] { return !w.session().view()->recording; }));
  EXPECT_FALSE(w.knowledgePanel()->isRecording());
  ASSERT_TRUE(waitUntil([] { return !visibleDialogs().empty(); }, 5000));
  const QString text = dialogText(visibleDialogs()[0]);
  EXPECT_TRUE(text.contains(QString::fromStdString(w.libraryPath()))) << text.toStdString();
  EXPECT_TRUE(text.contains("gone")) << text.toStdString();
  // Recording again stores into a new library at the path, not into the vanished file.
  w.knowledgePanel()->recordButton()->click();
  ASSERT_TRUE(waitUntil([&] { return w.session().view()->recording; }));
  EXPECT_TRUE(fs::exists(w.libraryPath()));
  ASSERT_TRUE(waitUntil(
      [&] { return simExperiences(adaptation::BehaviorLibrary::open(w.libraryPath())) > 0; },
      180000));
  // What the window counts is in the file (the view lags the file by up to one view period).
  EXPECT_LE(w.experiencesRecorded(),
            simExperiences(adaptation::BehaviorLibrary::open(w.libraryPath())));
}

TEST(StationSignals, SigintAtStartUpEndsCleanly) {
  const fs::path config = fs::temp_directory_path() / "ebba_menu_sigint_config";
  fs::remove_all(config);
  const std::string library = tempPath("ebba_menu_sigint.ebba");
  removeLibrary(library);
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("EBBA_NO_GL", "1");
  env.insert("XDG_CONFIG_HOME", QString::fromStdString(config.string()));
  p.setProcessEnvironment(env);
  p.start(EBBA_STATION, {"--library", QString::fromStdString(library), "--speed", "0"});
  ASSERT_TRUE(p.waitForStarted(10000));
  // Whenever it arrives once the handler is in place (here: while the window may still be
  // opening), Ctrl+C closes the window. The handler is there when the kernel lists SIGINT as
  // caught (/proc/PID/status, SigCgt).
  ASSERT_TRUE(waitUntil(
      [&] {
        std::ifstream status("/proc/" + std::to_string(p.processId()) + "/status");
        for (std::string line; std::getline(status, line);) {
          if (line.rfind("SigCgt:", 0) == 0) {
            return ((std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1ULL) != 0;
          }
        }
        return false;
      },
      30000));
  ASSERT_EQ(::kill(static_cast<pid_t>(p.processId()), SIGINT), 0);
  ASSERT_TRUE(p.waitForFinished(60000));
  const std::string err = p.readAllStandardError().toStdString();
  EXPECT_EQ(p.exitStatus(), QProcess::NormalExit) << err;
  EXPECT_EQ(p.exitCode(), 0) << err;
  EXPECT_NE(err.find("SIGINT: closing"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(config / "EBBA" / "ebba-station.conf"));
  EXPECT_NO_THROW(adaptation::BehaviorLibrary::open(library, "hexapod"));
}

TEST(StationStartUp, RecordIntoALibraryThatCannotBeUsedIsRefused) {
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("EBBA_NO_GL", "1");
  env.insert("XDG_CONFIG_HOME",
             QString::fromStdString((fs::temp_directory_path() / "ebba_menu_refuse").string()));
  p.setProcessEnvironment(env);
  p.start(EBBA_STATION, {"--library", "/nonexistent/dir/x.ebba", "--record", "--quit-after", "1"});
  ASSERT_TRUE(p.waitForFinished(60000));
  const std::string err = p.readAllStandardError().toStdString();
  EXPECT_EQ(p.exitStatus(), QProcess::NormalExit) << err;
  EXPECT_EQ(p.exitCode(), 2) << err;
  EXPECT_NE(
      err.find("--record: /nonexistent/dir/x.ebba: the folder /nonexistent/dir does not exist"),
      std::string::npos)
      << err;
}

namespace {

// ebba-station with these arguments for 0.2 s of simulated time (no GL, its settings under
// `config`): the exit code and stderr (and stdout into `out`).
std::pair<int, std::string> startBriefly(const QStringList& args, const std::string& config,
                                         QByteArray* out = nullptr) {
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("EBBA_NO_GL", "1");
  env.insert("XDG_CONFIG_HOME",
             QString::fromStdString((fs::temp_directory_path() / config).string()));
  p.setProcessEnvironment(env);
  p.start(EBBA_STATION, args + QStringList{"--quit-after", "0.2"});
  EXPECT_TRUE(p.waitForFinished(60000));
  if (out) *out = p.readAllStandardOutput().trimmed();
  return {p.exitCode(), p.readAllStandardError().toStdString()};
}

// The JSON object `--stats` prints as the last line of the station's stdout.
QJsonObject statsOf(const QByteArray& out) {
  return QJsonDocument::fromJson(out.mid(out.lastIndexOf('\n') + 1)).object();
}

}  // namespace

TEST(StationStartUp, BadPerceptionOptionsAreRefusedNamingTheOption) {
  auto start = [](const QStringList& args) { return startBriefly(args, "ebba_menu_perc"); };
  auto [code, err] = start({"--perception", "lidar"});
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("--perception must be sensed or ground-truth, not 'lidar'"), std::string::npos)
      << err;
  std::tie(code, err) = start({"--perception", "sensed", "--perception-pose", "gps"});
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("--perception-pose must be truth or odometry, not 'gps'"), std::string::npos)
      << err;
  std::tie(code, err) = start({"--show-map"});
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("--show-map and --show-rays need --perception sensed"), std::string::npos)
      << err;
  // The sensed station runs, map and rays shown from the start.
  std::tie(code, err) = start({"--perception", "sensed", "--perception-pose", "odometry",
                               "--show-map", "--show-rays", "--robot", "quadruped"});
  EXPECT_EQ(code, 0) << err;
}

// The station simulates the robot at its own physics (the hexapod's robot.yaml: the warm start
// at 10 sweeps), or with --physics rigid at the defaults; another value is refused at start-up.
TEST(StationStartUp, PhysicsOptionChoosesTheRobotsOrTheRigidSetting) {
  StationWindowOptions o = options("physics");
  {
    MainWindow w(o);
    const sim::PhysicsParams& p = w.station().simulation().world().params();
    EXPECT_TRUE(p.warm_start);
    EXPECT_EQ(p.iterations, 10);
    EXPECT_EQ(p.sweep_order, sim::SweepOrder::Trunk);
  }
  o.rigid_physics = true;
  {
    MainWindow w(o);
    const sim::PhysicsParams& p = w.station().simulation().world().params();
    EXPECT_FALSE(p.warm_start);
    EXPECT_EQ(p.iterations, 40);
    EXPECT_EQ(p.sweep_order, sim::SweepOrder::Creation);
  }
  auto [code, err] = startBriefly({"--physics", "soft"}, "ebba_menu_physics");
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("--physics must be robot or rigid, not 'soft'"), std::string::npos) << err;
  std::tie(code, err) = startBriefly({"--physics", "rigid"}, "ebba_menu_physics");
  EXPECT_EQ(code, 0) << err;
}

// The walking controller's options reach the station's controller (an operator records the
// quadruped's knowledge with the options its standard base is made with), and bad ones are
// refused at start-up, naming the option and the range ebba's commands accept.
TEST(StationStartUp, ControllerOptionsReachTheStationAndBadOnesAreRefused) {
  StationWindowOptions o = options("controller");
  o.robot = "quadruped";
  o.track = "drc";
  o.control.edr_inhibition = control::EdrInhibitionRule::Corner;
  o.control.lift_guard_s = 1.0;
  o.control.attitude_gain = 0.5;  // not the default (0), so that the overlay names it
  o.control.gravity_com_rate = 2.0;
  {
    MainWindow w(o);
    const control::ControllerOptions& c = w.station().options().control;
    EXPECT_EQ(c.edr_inhibition, control::EdrInhibitionRule::Corner);
    EXPECT_EQ(c.lift_guard_s, 1.0);
    EXPECT_EQ(c.attitude_gain, 0.5);
    EXPECT_EQ(c.gravity_com_rate, 2.0);
    // The overlay names them.
    w.show();
    const QString line =
        "controller: corner rule, lift guard 1 s, 0.02 m, attitude gain 0.5, COM feedback 2/s";
    EXPECT_TRUE(waitUntil([&] { return w.sceneView()->overlayLines().contains(line); }, 20000))
        << w.sceneView()->overlayLines().join(" | ").toStdString();
  }
  auto start = [](const QStringList& args) { return startBriefly(args, "ebba_menu_ctrl"); };
  for (const auto& [args, message] :
       {std::pair<QStringList, std::string>{{"--edr-inhibition", "diagonal"},
                                            "--edr-inhibition must be axes or corner, not "
                                            "'diagonal'"},
        {{"--lift-guard", "11"}, "--lift-guard needs a number from 0 to 10, not '11'"},
        {{"--lift-guard-margin", "0.5"}, "--lift-guard-margin needs a number from -0.1 to 0.2"},
        {{"--attitude-gain", "half"}, "--attitude-gain needs a number from 0 to 1, not 'half'"},
        {{"--gravity-com-rate", "-1"}, "--gravity-com-rate needs a number from 0 to 20"}}) {
    const auto [code, err] = start(args);
    EXPECT_EQ(code, 2) << message << err;
    EXPECT_NE(err.find(message), std::string::npos) << err;
  }
  const auto [code, err] =
      start({"--robot", "quadruped", "--track", "drc", "--edr-inhibition", "corner", "--lift-guard",
             "1", "--attitude-gain", "0", "--gravity-com-rate", "2"});
  EXPECT_EQ(code, 0) << err;
  // A controller file, with a single option on top of it: --stats names what the controller ran
  // with.
  const std::string file = (fs::temp_directory_path() / "ebba_menu_ctrl.yaml").string();
  std::ofstream(file) << "edr_inhibition: corner\nlift_guard_s: 2\nattitude_gain: 0.1\n";
  QByteArray out;
  const auto [fileCode, fileErr] =
      startBriefly({"--robot", "quadruped", "--controller", QString::fromStdString(file),
                    "--gravity-com-rate", "3", "--stats"},
                   "ebba_menu_ctrl", &out);
  ASSERT_EQ(fileCode, 0) << fileErr;
  const QJsonObject c = statsOf(out)["controller"].toObject();
  EXPECT_EQ(c["edr_inhibition"].toString(), "corner") << out.toStdString();
  EXPECT_EQ(c["lift_guard_s"].toDouble(), 2.0);
  EXPECT_EQ(c["attitude_gain"].toDouble(), 0.1);
  EXPECT_EQ(c["gravity_com_rate"].toDouble(), 3.0);  // the option over the file's default
  // A bad file is refused naming its line and field; a missing one naming it.
  std::ofstream(file) << "lift_guard_s: 1\nattitude_gain: 3\n";
  const auto [badCode, badErr] = start({"--controller", QString::fromStdString(file)});
  EXPECT_EQ(badCode, 2) << badErr;
  EXPECT_NE(badErr.find("--controller: " + file +
                        ":2: field 'attitude_gain': must be a number "
                        "from 0 to 1"),
            std::string::npos)
      << badErr;
  fs::remove(file);
  const auto [noCode, noErr] = start({"--controller", QString::fromStdString(file)});
  EXPECT_EQ(noCode, 2) << noErr;
  EXPECT_NE(noErr.find(file + ": cannot open file"), std::string::npos) << noErr;
}

// The follower's top speed is the robot's (robot.yaml follower: max_velocity_x: the hexapod's
// 0.15 m/s, the quadruped's 0.1) unless --max-velocity sets another; a bad one is refused at
// start-up naming the option and its range.
TEST(StationStartUp, FollowerTopSpeedIsTheRobotsUnlessGiven) {
  StationWindowOptions o = options("maxvel");
  {
    MainWindow w(o);
    EXPECT_DOUBLE_EQ(w.station().follower().options().max_velocity_x, 0.15);
  }
  o.robot = "quadruped";
  {
    MainWindow w(o);
    EXPECT_DOUBLE_EQ(w.station().follower().options().max_velocity_x, 0.1);
  }
  o.max_velocity = 0.06;
  {
    MainWindow w(o);
    EXPECT_DOUBLE_EQ(w.station().follower().options().max_velocity_x, 0.06);
  }
  auto start = [](const QStringList& args) { return startBriefly(args, "ebba_menu_maxvel"); };
  for (const QString bad : {"2", "0", "fast"}) {
    const auto [code, err] = start({"--max-velocity", bad});
    EXPECT_EQ(code, 2) << err;
    EXPECT_NE(err.find("--max-velocity needs a speed from 0.01 to 1 m/s, not '" +
                       bad.toStdString() + "'"),
              std::string::npos)
        << err;
  }
  const auto [code, err] = start({"--max-velocity", "0.12", "--follow-path"});
  EXPECT_EQ(code, 0) << err;
}

// The configurators' options are ebba run's (one table and parser, configurator_options.h): the
// station's Session runs with those given (--stats names them as ebba run's report does), and a
// bad one is refused at start-up with ebba run's message.
TEST(StationStartUp, TheConfiguratorsOptionsAreEbbaRuns) {
  // The options that are not the defaults are named in the overlay, as the controller's are.
  {
    StationWindowOptions o = options("conf");
    o.autonomous.k = 5;
    o.autonomous.model.optimizer = adaptation::ConfiguratorOptimizer::Pso;
    o.autonomous.model.max_seconds = 0.0;
    MainWindow w(o);
    EXPECT_EQ(w.session().options().autonomous.k, 5);
    w.show();
    const QString line =
        "configurator: K 5, optimizer pso, search budget unlimited (evaluations only)";
    EXPECT_TRUE(waitUntil([&] { return w.sceneView()->overlayLines().contains(line); }, 20000))
        << w.sceneView()->overlayLines().join(" | ").toStdString();
  }
  {
    MainWindow w(options("conf"));
    w.show();
    EXPECT_TRUE(waitUntil([&] { return !w.sceneView()->overlayLines().isEmpty(); }, 20000));
    for (const QString& l : w.sceneView()->overlayLines()) {
      EXPECT_FALSE(l.startsWith("configurator:")) << l.toStdString();
    }
  }
  QByteArray out;
  const auto [code, err] = startBriefly(
      {"--k", "4", "--merge", "all", "--context-exponent", "20", "--velocity-source", "eq39",
       "--optimizer", "pso", "--no-uncertainty", "--budget-s", "0", "--no-obstacle-clearance",
       "--model-step-lengths", "command", "--model-posterior", "targets", "--stats"},
      "ebba_menu_conf", &out);
  ASSERT_EQ(code, 0) << err;
  const QJsonObject c = statsOf(out)["configurator"].toObject();
  EXPECT_EQ(c["k"].toInt(), 4) << out.toStdString();
  EXPECT_EQ(c["merge"].toString(), "all");
  EXPECT_EQ(c["context_exponent"].toDouble(), 20.0);
  EXPECT_EQ(c["velocity_source"].toString(), "eq39");
  EXPECT_EQ(c["optimizer"].toString(), "pso");
  EXPECT_EQ(c["uncertainty"].toBool(), false);
  EXPECT_EQ(c["search_budget_s"].toDouble(), 0.0);
  EXPECT_TRUE(c["obstacle_clearance_m"].isNull());
  EXPECT_EQ(c["model_step_lengths"].toString(), "command");
  EXPECT_EQ(c["model_posterior"].toString(), "targets");
  // Not given: the defaults.
  QByteArray plain;
  ASSERT_EQ(startBriefly({"--stats"}, "ebba_menu_conf", &plain).first, 0);
  const QJsonObject d = statsOf(plain)["configurator"].toObject();
  EXPECT_EQ(d["k"].toInt(), 3) << plain.toStdString();
  EXPECT_EQ(d["optimizer"].toString(), "cmaes");
  EXPECT_EQ(d["search_budget_s"].toDouble(), 1.0);
  EXPECT_EQ(d["model_step_lengths"].toString(), "searched");
  for (const auto& [args, message] :
       {std::pair<QStringList, std::string>{{"--k", "0"},
                                            "option --k: 0 is out of range (1 to 50)"},
        {{"--budget-s", "-1"}, "option --budget-s: -1 is out of range (0 to 3600)"},
        {{"--optimizer", "simplex"}, "--optimizer: unknown optimizer 'simplex'"},
        {{"--obstacle-clearance", "0.1", "--no-obstacle-clearance"}, "exclude each other"},
        {{"--model-step-lengths", "command", "--velocity-source", "hybrid"},
         "--model-step-lengths command needs --velocity-source eq39, not hybrid"}}) {
    const auto [badCode, badErr] = startBriefly(args, "ebba_menu_conf");
    EXPECT_EQ(badCode, 2) << message << badErr;
    EXPECT_NE(badErr.find(message), std::string::npos) << badErr;
  }
}

// --- --stats: the frame statistics of a real station ---------------------------------------

TEST(StationStats, StatsReportFramePercentilesSpeedAndTheViewsShare) {
  const fs::path config = fs::temp_directory_path() / "ebba_menu_stats_config";
  fs::remove_all(config);
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("XDG_CONFIG_HOME", QString::fromStdString(config.string()));  // not the user's
  p.setProcessEnvironment(env);
  p.start(EBBA_STATION, {"--robot", "hexapod", "--track", "flat", "--speed", "1", "--quit-after",
                         "2", "--stats"});
  ASSERT_TRUE(p.waitForStarted(10000));
  ASSERT_TRUE(p.waitForFinished(120000));
  ASSERT_EQ(p.exitCode(), 0) << p.readAllStandardError().toStdString();
  const QByteArray out = p.readAllStandardOutput().trimmed();
  const QJsonObject j = statsOf(out);
  ASSERT_FALSE(j.isEmpty()) << out.toStdString();
  // sim_time_s is what was simulated while the event loop ran (the simulation thread starts a
  // little before it), so at most the 2 s asked for, and most of it.
  const double sim = j["sim_time_s"].toDouble();
  EXPECT_LE(sim, 2.0 + 1e-6) << out.toStdString();
  EXPECT_GT(sim, 1.5) << out.toStdString();
  EXPECT_DOUBLE_EQ(j["real_time_factor_requested"].toDouble(), 1.0);
  // The achieved factor is simulated over wall time (printed with 3 decimals each).
  EXPECT_NEAR(j["real_time_factor"].toDouble(), sim / j["wall_s"].toDouble(), 2e-3);
  const double share = j["view_share"].toDouble();
  EXPECT_GT(share, 0.05) << out.toStdString();
  EXPECT_LT(share, 1.0);
  if (j["gl"].toBool()) {
    const QJsonObject f = j["frame_ms"].toObject();
    ASSERT_GT(f["n"].toInt(), 0) << out.toStdString();
    EXPECT_EQ(f["n"].toInt(), j["frames"].toInt() - 1);  // intervals between the frames
    EXPECT_LE(f["p50"].toDouble(), f["p95"].toDouble());
    EXPECT_LE(f["p95"].toDouble(), f["p99"].toDouble());
    EXPECT_LE(f["p99"].toDouble(), f["max"].toDouble());
    EXPECT_GT(f["p50"].toDouble(), 0.0);
  }
}
