// The station window's layout (under xvfb-run): the 3D view's share of the window, docks that
// never overlap or clip in a small window, a saved layout of another version ignored, the
// Panels action and the default layout. Geometry only: nothing here depends on timing.
#include <gtest/gtest.h>

#include <QAction>
#include <QDockWidget>
#include <QScreen>
#include <QSettings>
#include <QTest>
#include <filesystem>

#include "app/gui/main_window.h"
#include "widgets/knowledge_panel.h"
#include "widgets/scene_view.h"

#include "gui_wait.h"
#include "station_options.h"

using namespace ebba;
using ebba::app::MainWindow;
using ebba::app::StationWindowOptions;
namespace fs = std::filesystem;

namespace {

StationWindowOptions options(const std::string& tag) {
  return freshStationOptions("ebba_layout_" + tag);
}

// Shows the window at size and lets the layout settle (the docks' sizes are applied on show).
bool showAt(MainWindow& w, QSize size) {
  w.resize(size);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return false;
  QTest::qWait(50);
  return true;
}

// The widget's rectangle in the window's coordinates.
QRect inWindow(const QWidget* widget, const QWidget* window) {
  return QRect(widget->mapTo(window, QPoint(0, 0)), widget->size());
}

double viewShare(const MainWindow& w) {
  const QSize v = w.sceneView()->size();
  return static_cast<double>(v.width()) * v.height() / (double(w.width()) * w.height());
}

// The docks an operator sees: shown, and in the window (the tabs behind the one in front stay
// "visible" to Qt but are moved out of the window).
QList<QDockWidget*> visibleDocks(const MainWindow& w) {
  QList<QDockWidget*> docks;
  for (QDockWidget* d : w.findChildren<QDockWidget*>()) {
    if (d->isVisible() && inWindow(d, &w).intersects(w.rect())) docks << d;
  }
  return docks;
}

bool inFront(const MainWindow& w, const QDockWidget* d) {
  return visibleDocks(w).contains(const_cast<QDockWidget*>(d));
}

// Every visible dock inside the window, none overlapping another or the 3D view, none smaller
// than its content's minimum (which a dock squeezed by the others would be).
void expectDocksApart(const MainWindow& w, const std::string& when) {
  const QRect window = w.rect();
  const QRect view = inWindow(w.sceneView(), &w);
  const QList<QDockWidget*> docks = visibleDocks(w);
  for (int i = 0; i < docks.size(); ++i) {
    const QRect r = inWindow(docks[i], &w);
    const std::string name = docks[i]->objectName().toStdString() + " " + when;
    EXPECT_TRUE(window.contains(r)) << name;
    EXPECT_FALSE(r.intersects(view)) << name;
    EXPECT_GE(docks[i]->width(), docks[i]->minimumSizeHint().width()) << name;
    EXPECT_GE(docks[i]->height(), docks[i]->minimumSizeHint().height()) << name;
    for (int j = i + 1; j < docks.size(); ++j) {
      EXPECT_FALSE(r.intersects(inWindow(docks[j], &w)))
          << name << " overlaps " << docks[j]->objectName().toStdString();
    }
  }
}

}  // namespace

TEST(StationLayout, TheViewGetsMostOfA1280x800Window) {
  MainWindow w(options("share"));
  ASSERT_TRUE(showAt(w, QSize(1280, 800)));
  // The window is what was asked (no dock forces it taller than a 1280x800 screen).
  EXPECT_EQ(w.size(), QSize(1280, 800));
  EXPECT_GE(viewShare(w), 0.55) << w.sceneView()->width() << "x" << w.sceneView()->height();
  // All docks in one column beside the view: the view spans the window's central height.
  const QRect view = inWindow(w.sceneView(), &w);
  for (QDockWidget* d : w.findChildren<QDockWidget*>()) {
    EXPECT_EQ(w.dockWidgetArea(d), Qt::RightDockWidgetArea) << d->objectName().toStdString();
    EXPECT_FALSE(d->isFloating()) << d->objectName().toStdString();
  }
  for (QDockWidget* d : visibleDocks(w)) EXPECT_GE(inWindow(d, &w).left(), view.right());
  // The panels share the column as tabs: the run control and one panel are shown.
  EXPECT_EQ(visibleDocks(w).size(), 2);
  expectDocksApart(w, "at 1280x800");
}

TEST(StationLayout, At1024x700NoDocksOverlapAndTheViewKeepsItsRoom) {
  MainWindow w(options("small"));
  ASSERT_TRUE(showAt(w, QSize(1024, 700)));
  EXPECT_EQ(w.size(), QSize(1024, 700));
  EXPECT_GE(w.sceneView()->width(), 480);
  EXPECT_GE(w.sceneView()->height(), 480);
  // Each tab in front in turn: every panel fits without clipping or covering another.
  for (QDockWidget* d : w.findChildren<QDockWidget*>()) {
    d->raise();
    QTest::qWait(20);
    ASSERT_TRUE(inFront(w, d)) << d->objectName().toStdString();
    expectDocksApart(w, "with " + d->objectName().toStdString() + " in front");
    EXPECT_GE(w.sceneView()->width(), 480);
  }
}

TEST(StationLayout, ALayoutSavedByAnotherVersionIsIgnored) {
  const StationWindowOptions o = options("oldstate");
  {
    // The old layout: telemetry under the view, behavior left of it (saved without a version).
    MainWindow w(o);
    ASSERT_TRUE(showAt(w, QSize(1280, 800)));
    w.addDockWidget(Qt::BottomDockWidgetArea, w.findChild<QDockWidget*>("telemetryDock"));
    w.addDockWidget(Qt::LeftDockWidgetArea, w.findChild<QDockWidget*>("behaviorDock"));
    QTest::qWait(20);
    ASSERT_LT(viewShare(w), 0.55);
    QSettings s(QString::fromStdString(o.settings_file), QSettings::IniFormat);
    s.setValue("window/geometry", w.saveGeometry());
    s.setValue("window/state", w.saveState());  // version 0
  }
  MainWindow again(o);
  ASSERT_TRUE(showAt(again, QSize(1280, 800)));
  EXPECT_EQ(again.dockWidgetArea(again.findChild<QDockWidget*>("telemetryDock")),
            Qt::RightDockWidgetArea);
  EXPECT_EQ(again.dockWidgetArea(again.findChild<QDockWidget*>("behaviorDock")),
            Qt::RightDockWidgetArea);
  EXPECT_GE(viewShare(again), 0.55);
}

TEST(StationLayout, ALayoutOfThisVersionIsRestored) {
  const StationWindowOptions o = options("newstate");
  {
    MainWindow w(o);
    ASSERT_TRUE(showAt(w, QSize(1280, 800)));
    w.addDockWidget(Qt::BottomDockWidgetArea, w.findChild<QDockWidget*>("telemetryDock"));
    w.close();  // saves the layout
  }
  MainWindow again(o);
  ASSERT_TRUE(showAt(again, QSize(1280, 800)));
  EXPECT_EQ(again.dockWidgetArea(again.findChild<QDockWidget*>("telemetryDock")),
            Qt::BottomDockWidgetArea);
  // View > Default layout puts it back in the column.
  QAction* reset = again.findChild<QAction*>("actionDefaultLayout");
  ASSERT_NE(reset, nullptr);
  reset->trigger();
  QTest::qWait(20);
  EXPECT_EQ(again.dockWidgetArea(again.findChild<QDockWidget*>("telemetryDock")),
            Qt::RightDockWidgetArea);
  EXPECT_GE(viewShare(again), 0.55);
}

TEST(StationLayout, PanelsHideAllDocksAndBringTheSameBack) {
  MainWindow w(options("panels"));
  ASSERT_TRUE(showAt(w, QSize(1280, 800)));
  QDockWidget* scores = w.findChild<QDockWidget*>("scoreDock");
  scores->raise();
  w.findChild<QDockWidget*>("telemetryDock")->hide();  // closed by the operator before
  QTest::qWait(20);
  const double share = viewShare(w);
  w.panelsAction()->setChecked(false);
  QTest::qWait(20);
  EXPECT_TRUE(visibleDocks(w).isEmpty());
  EXPECT_GT(viewShare(w), 0.85);  // all but the menu and the status bar
  EXPECT_GT(viewShare(w), share);
  w.panelsAction()->setChecked(true);
  QTest::qWait(20);
  EXPECT_TRUE(w.findChild<QDockWidget*>("runDock")->isVisible());
  EXPECT_TRUE(w.findChild<QDockWidget*>("telemetryDock")->isHidden());  // stays closed
  EXPECT_EQ(visibleDocks(w).size(), 2);
  EXPECT_NEAR(viewShare(w), share, 0.01);
}

TEST(StationLayout, AnAutonomousModeBringsItsPanelToTheFront) {
  MainWindow w(options("modepanel"));
  ASSERT_TRUE(showAt(w, QSize(1280, 800)));
  QDockWidget* behavior = w.findChild<QDockWidget*>("behaviorDock");
  QDockWidget* knowledge = w.findChild<QDockWidget*>("knowledgeDock");
  EXPECT_TRUE(inFront(w, behavior));
  EXPECT_FALSE(inFront(w, knowledge));  // a tab behind the behavior panel
  w.setMode(app::Mode::CaseBased);
  QTest::qWait(20);
  EXPECT_TRUE(inFront(w, knowledge));
  EXPECT_EQ(w.knowledgePanel()->page(), widgets::KnowledgePanel::Page::CaseRanking);
  w.setMode(app::Mode::ModelBased);
  QTest::qWait(20);
  EXPECT_EQ(w.knowledgePanel()->page(), widgets::KnowledgePanel::Page::ModelSlice);
  w.setMode(app::Mode::Manual);
  QTest::qWait(20);
  EXPECT_TRUE(inFront(w, behavior));
  EXPECT_FALSE(inFront(w, knowledge));
}

TEST(StationLayout, TheWindowFitsTheScreen) {
  const QRect avail(0, 0, 1024, 600);
  EXPECT_EQ(MainWindow::defaultSize(avail), QSize(1024, 600));
  EXPECT_EQ(MainWindow::defaultSize(QRect(0, 0, 1920, 1080)), QSize(1280, 800));
  MainWindow w(options("fit"));
  w.resize(4000, 3000);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  w.fitToScreen();
  QTest::qWait(20);
  const QRect screen = w.screen()->availableGeometry();
  EXPECT_LE(w.frameGeometry().height(), screen.height());
  EXPECT_LE(w.frameGeometry().width(), screen.width());
  EXPECT_TRUE(screen.contains(w.frameGeometry()))
      << w.frameGeometry().x() << "," << w.frameGeometry().y();
}

TEST(StationLayout, WindowSizeIsParsedAndBadSizesAreRefused) {
  int w = 0, h = 0;
  EXPECT_TRUE(app::parseWindowSize("1280x1024", &w, &h));
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 1024);
  EXPECT_TRUE(app::parseWindowSize("1024X700", &w, &h));
  EXPECT_EQ(w, 1024);
  EXPECT_EQ(h, 700);
  for (const char* bad : {"", "1280", "x1024", "1280x", "1280x1024x3", "-1280x1024", "1280 x 1024",
                          "100x100", "99999x800", "1280x0800000", "12a0x800", "1280,800"}) {
    w = h = 7;
    EXPECT_FALSE(app::parseWindowSize(bad, &w, &h)) << bad;
    EXPECT_EQ(w, 7) << bad;
    EXPECT_EQ(h, 7) << bad;
  }
}

TEST(StationLayout, AWindowSizeWinsOverTheSavedGeometryAndFitsTheScreen) {
  StationWindowOptions o = options("sized");
  {
    MainWindow w(o);
    ASSERT_TRUE(showAt(w, QSize(1280, 800)));
    w.close();  // saves a 1280x800 geometry
  }
  o.window_width = 1100;
  o.window_height = 720;
  {
    MainWindow w(o);
    EXPECT_EQ(w.size(), QSize(1100, 720));
  }
  o.window_width = 16000;
  o.window_height = 12000;
  MainWindow big(o);
  const QRect screen = QGuiApplication::primaryScreen()->availableGeometry();
  EXPECT_LE(big.width(), screen.width());
  EXPECT_LE(big.height(), screen.height());
}
