// The station's run history as an operator uses it (under xvfb-run): the library's past runs in
// the Scores tab, two of them selected and compared along the path, and `ebba-station --compare
// A,B` opening that comparison or refusing run ids the library does not have.
#include <gtest/gtest.h>

#include <qwt_plot_curve.h>
#include <QDockWidget>
#include <QLabel>
#include <QProcess>
#include <QPushButton>
#include <QTableWidget>
#include <filesystem>

#include "adaptation/knowledge_base.h"
#include "adaptation/library_config.h"
#include "app/gui/main_window.h"
#include "widgets/run_compare_plot.h"
#include "widgets/score_board.h"

#include "station_options.h"

using namespace ebba;
using ebba::app::MainWindow;
namespace fs = std::filesystem;

namespace {

// A run of `metres` along drc, its overall score rising to `overall` percent, 1 s per 0.1 m.
adaptation::RunEntry runWithTrace(const std::string& who, double metres, double overall) {
  adaptation::RunEntry r;
  r.started = "2026-12-20T10:00:00Z";
  r.robot = "hexapod";
  r.track = "flat";
  r.operator_name = who;
  r.mode = "manual";
  r.duration_s = metres * 10.0;
  r.overall = overall;
  r.progress = metres / 20.0;
  for (int i = 0; i <= static_cast<int>(metres * 2); ++i) {
    adaptation::RunTracePoint p;
    p.s_m = 0.5 * i;
    p.t_s = 5.0 * i;
    p.overall = overall * p.s_m / metres;
    p.accuracy = 90.0;
    r.trace.push_back(p);
  }
  return r;
}

// A library with two traced runs (ids 1 and 2) and one without a trace (id 3).
std::string libraryWithRuns(const std::string& tag) {
  const ebba::app::StationWindowOptions o = freshStationOptions("ebba_runs_" + tag);
  auto lib = adaptation::BehaviorLibrary::create(
      o.library,
      adaptation::LibraryConfig::loadFile(adaptation::LibraryConfig::fileFor("hexapod")));
  lib.storeRun(runWithTrace("ann", 4.0, 60.0));
  lib.storeRun(runWithTrace("ben", 3.0, 75.0));
  adaptation::RunEntry old = runWithTrace("old", 2.0, 50.0);
  old.trace.clear();
  lib.storeRun(old);
  return o.library;
}

}  // namespace

TEST(StationRuns, TwoPastRunsSelectedInTheScoresTabAreComparedAlongThePath) {
  ebba::app::StationWindowOptions o = freshStationOptions("ebba_runs_window");
  o.library = libraryWithRuns("window");
  MainWindow w(o);
  w.show();
  widgets::ScoreBoard* board = w.scoreBoard();
  QTableWidget* table = board->pastRunsTable();
  ASSERT_EQ(table->rowCount(), 3);
  table->setSelectionMode(QAbstractItemView::MultiSelection);
  table->selectRow(0);
  table->selectRow(1);
  ASSERT_TRUE(board->compareButton()->isEnabled());
  board->compareButton()->click();  // the window answers with the comparison
  ASSERT_TRUE(board->isShowingComparison());
  widgets::RunComparePlot* plot = board->comparePlot();
  EXPECT_EQ(plot->curve(0)->dataSize(), 9u);  // ann: 0 .. 4 m every 0.5 m
  EXPECT_EQ(plot->curve(1)->dataSize(), 7u);  // ben: 0 .. 3 m
  // Over the 3 m both covered ben's overall climbs at 25 points/m, ann's at 15: 30 points apart
  // at 3 m, 15 on average along the path.
  const std::string lead = plot->leadText().toStdString();
  EXPECT_NE(lead.find("Over the 3.0 m both covered, B's overall is 15.0 points above A's"),
            std::string::npos)
      << lead;
  EXPECT_NE(lead.find("30.0 points above at 3.0 m"), std::string::npos) << lead;

  // The same through compareRuns (as --compare does), and its refusals.
  board->showLive();
  EXPECT_EQ(w.compareRuns(2, 1), "");
  EXPECT_TRUE(board->isShowingComparison());
  EXPECT_TRUE(plot->curve(0)->title().text().contains("ben"));
  EXPECT_NE(w.compareRuns(1, 9).find("no run 9 in " + o.library), std::string::npos);
  EXPECT_NE(w.compareRuns(1, 3).find("run 3 has no score trace"), std::string::npos);
}

TEST(StationRuns, CompareOnTheCommandLineOpensTheComparisonOrRefusesUnknownRuns) {
  const std::string library = libraryWithRuns("cli");
  auto start = [&](const QStringList& args) {
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("EBBA_NO_GL", "1");
    env.insert("XDG_CONFIG_HOME",
               QString::fromStdString((fs::temp_directory_path() / "ebba_runs_cli").string()));
    p.setProcessEnvironment(env);
    p.start(EBBA_STATION, QStringList{"--library", QString::fromStdString(library)} + args +
                              QStringList{"--quit-after", "0.2"});
    EXPECT_TRUE(p.waitForFinished(60000));
    return std::make_pair(p.exitCode(), p.readAllStandardError().toStdString());
  };
  auto [code, err] = start({"--compare", "1,2"});
  EXPECT_EQ(code, 0) << err;
  std::tie(code, err) = start({"--compare", "1,7"});
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("--compare: no run 7 in " + library), std::string::npos) << err;
  std::tie(code, err) = start({"--compare", "1"});
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("--compare needs two run ids A,B"), std::string::npos) << err;
}
