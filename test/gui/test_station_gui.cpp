// The operator station as an operator uses it (under xvfb-run): docks, live behavior edits
// through the command queue, recording, autonomous mode, prioritization, scores, persistence.
#include <gtest/gtest.h>

#include <QDockWidget>
#include <QElapsedTimer>
#include <QSettings>
#include <QTest>
#include <filesystem>
#include <fstream>

#include "adaptation/knowledge_base.h"
#include "app/gui/main_window.h"
#include "widgets/behavior_panel.h"
#include "widgets/drive_control.h"
#include "widgets/prioritization_panel.h"
#include "widgets/run_control.h"
#include "widgets/score_board.h"

#include "gui_wait.h"
#include "station_options.h"

using namespace ebba;
using ebba::app::MainWindow;
using ebba::app::StationWindowOptions;
namespace fs = std::filesystem;

namespace {

StationWindowOptions options(const std::string& tag) {
  return freshStationOptions("ebba_gui_" + tag);
}

}  // namespace

TEST(StationGui, OpensWithAllDocks) {
  MainWindow w(options("docks"));
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  for (const char* name : {"behaviorDock", "runDock", "prioritizationDock", "scoreDock",
                           "knowledgeDock", "telemetryDock"}) {
    EXPECT_NE(w.findChild<QDockWidget*>(name), nullptr) << name;
  }
}

TEST(StationGui, BehaviorEditReachesTheStation) {
  MainWindow w(options("edit"));
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  control::Behavior b = w.behaviorPanel()->behavior();
  b[control::Param::t_cycle] = 3.0;
  emit w.behaviorPanel()->behaviorEdited(b);  // what a slider release sends
  ASSERT_TRUE(
      waitUntil([&] { return w.station().state()->commanded[control::Param::t_cycle] == 3.0; }));
}

TEST(StationGui, RecordingThenAutonomousModeThenPrioritization) {
  MainWindow w(options("record"));
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  w.setRecording(true);
  w.station().post([](app::Station& s) { s.setFollowPath(true); });
  const double t0 = w.station().state()->time_s;
  ASSERT_TRUE(waitUntil([&] { return w.station().state()->time_s > t0 + 20.0; }, 120000));
  ASSERT_TRUE(waitUntil([&] { return w.experiencesRecorded() > 0; }));
  // The drive panel shows the follower's command in force, not the operator's zero.
  auto* drive = w.findChild<widgets::DriveControl*>();
  ASSERT_NE(drive, nullptr);
  ASSERT_TRUE(waitUntil([&] { return drive->showsExternalCommand(); }));
  EXPECT_TRUE(drive->commandText().startsWith("follower: vx 0."))
      << drive->commandText().toStdString();
  EXPECT_FALSE(drive->commandText().startsWith("follower: vx 0.00"))
      << drive->commandText().toStdString();
  {
    auto lib = adaptation::BehaviorLibrary::open(w.libraryPath(), "hexapod");
    adaptation::ExperienceFilter f;
    f.setup = "sim";
    EXPECT_GT(lib.experienceCount(f), 0);
  }
  // Autonomous case-based mode: the behavior panel turns read-only and shows the choice.
  w.runControl()->setMode(widgets::RunControl::Mode::AutonomousCaseBased);
  emit w.runControl()->modeChanged(widgets::RunControl::Mode::AutonomousCaseBased);
  EXPECT_TRUE(w.behaviorPanel()->isReadOnly());
  ASSERT_TRUE(waitUntil([&] { return w.modeName() == "autonomous case-based"; }));
  ASSERT_TRUE(
      waitUntil([&] { return w.behaviorPanel()->behavior() == w.station().state()->applied; }));
  // A prioritization change reaches the configurator.
  widgets::Weights weights{};
  weights.fill(0.0);
  weights[8] = 1.0;  // epd
  emit w.prioritizationPanel()->prioritizationChanged(weights);
  ASSERT_TRUE(waitUntil([&] { return w.configuratorWeights()[8] == 1.0; }));
  EXPECT_EQ(w.configuratorWeights()[0], 0.0);
  // The model-based mode trains its model from the same library and drives too.
  emit w.runControl()->modeChanged(widgets::RunControl::Mode::AutonomousModelBased);
  ASSERT_TRUE(waitUntil([&] { return w.modeName() == "autonomous model-based"; }));
  const double tm = w.station().state()->time_s;
  ASSERT_TRUE(waitUntil([&] { return w.station().state()->time_s > tm + 3.0; }));
  EXPECT_TRUE(w.runner().lastError().empty()) << w.runner().lastError();
  // The score board has been updated by the run.
  ASSERT_TRUE(waitUntil([&] { return w.scoreBoard()->scores().accuracy > 0.0; }));
}

TEST(StationGui, LayoutPersistsAcrossRestarts) {
  const StationWindowOptions o = options("layout");
  QByteArray state;
  {
    MainWindow w(o);
    w.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
    w.findChild<QDockWidget*>("telemetryDock")->hide();
    state = w.saveState(MainWindow::kLayoutVersion);
    w.close();
  }
  QSettings s(QString::fromStdString(o.settings_file), QSettings::IniFormat);
  EXPECT_EQ(s.value("window/state").toByteArray(), state);
  MainWindow again(o);
  again.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&again));
  EXPECT_FALSE(again.findChild<QDockWidget*>("telemetryDock")->isVisible());
}

TEST(StationGui, FinishedTrackShowsTheReportAndJoinsThePastRuns) {
  const fs::path track = fs::temp_directory_path() / "ebba_gui_short.yaml";
  {
    std::ofstream f(track);
    f << "name: short\nstart: {x: 0, y: 0, yaw_deg: 0}\nbounds: {x: [-2, 4], y: [-2, 2]}\n"
         "path: [[0, 0], [1.0, 0]]\n";
  }
  StationWindowOptions o = options("report");
  o.track = track.string();
  MainWindow w(o);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  w.station().post([](app::Station& s) { s.setFollowPath(true); });
  ASSERT_TRUE(waitUntil([&] { return w.scoreBoard()->isShowingReport(); }, 120000));
  // The run joins the library's run history, where the next start finds it.
  const auto runs = adaptation::BehaviorLibrary::open(w.libraryPath(), "hexapod").runs();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_TRUE(runs[0].completed);
  EXPECT_EQ(runs[0].track, "short");
  EXPECT_EQ(runs[0].operator_name, "tester");
}
