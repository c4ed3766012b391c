// The station window under a real display (xvfb-run in ./ebba.sh test).
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QOpenGLWindow>
#include <QSignalSpy>
#include <QTest>
#include <QWindow>
#include <cstdlib>
#include <string>

#include "app/gui/main_window.h"
#include "widgets/scene_view.h"

using ebba::app::MainWindow;
using ebba::app::StationWindowOptions;

namespace {

// Waits (processing events) until the station's simulated time reaches t.
bool waitForSimTime(MainWindow& w, double t, int timeout_ms = 30000) {
  QElapsedTimer timer;
  timer.start();
  while (w.station().snapshot()->time_s < t) {
    if (timer.elapsed() > timeout_ms) return false;
    QTest::qWait(20);
  }
  return true;
}

// Share of pixels in the central square that differ clearly from the colour of the corner.
double centreDifference(const QImage& img) {
  const QColor bg = img.pixelColor(5, img.height() - 5);
  const int cx = img.width() / 2, cy = img.height() / 2,
            r = std::min(img.width(), img.height()) / 8;
  int differ = 0, total = 0;
  for (int y = cy - r; y < cy + r; ++y) {
    for (int x = cx - r; x < cx + r; ++x) {
      const QColor c = img.pixelColor(x, y);
      const int d = std::abs(c.red() - bg.red()) + std::abs(c.green() - bg.green()) +
                    std::abs(c.blue() - bg.blue());
      differ += d > 60;
      ++total;
    }
  }
  return static_cast<double>(differ) / total;
}

}  // namespace

TEST(StationWindow, OpensAndTheSimulationRuns) {
  StationWindowOptions o;
  o.robot = "hexapod";
  o.track = "flat";
  o.speed = 0.0;
  MainWindow w(o);
  w.resize(1024, 700);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QSignalSpy spy(&w, &MainWindow::refreshed);
  ASSERT_TRUE(spy.wait(5000));
  ASSERT_TRUE(waitForSimTime(w, 0.5));
  EXPECT_FALSE(w.station().diverged());
}

TEST(StationWindow, ThreeDViewShowsTheRobot) {
  StationWindowOptions o;
  o.robot = "hexapod";
  o.track = "flat";
  o.speed = 0.0;
  MainWindow w(o);
  w.resize(1024, 700);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_TRUE(w.sceneView()->hasGl()) << "no OpenGL context under this display";
  ASSERT_TRUE(waitForSimTime(w, 0.3));
  w.runner().setPaused(true);
  QTest::qWait(200);
  ASSERT_GT(w.sceneView()->framesRendered(), 0);
  const QImage img = w.sceneView()->grabView();
  ASSERT_FALSE(img.isNull());
  // The follow camera centres the robot: its body and legs cover much of the centre.
  EXPECT_GT(centreDifference(img), 0.2);
}

// The 3D view is a native GL window in a container: it never takes the keyboard focus (the
// station's keys live in the widget world), a click gives the focus to the scene view, and the
// station's screenshot shows what the GL window shows (QWidget::grab alone leaves it empty).
TEST(StationWindow, AClickInTheViewGivesItTheKeysAndTheScreenshotShowsIt) {
  StationWindowOptions o;
  o.robot = "hexapod";
  o.track = "flat";
  o.speed = 0.0;
  o.restore_layout = false;
  MainWindow w(o);
  w.resize(1024, 700);
  w.show();
  w.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&w));
  ASSERT_TRUE(w.sceneView()->hasGl()) << "no OpenGL context under this display";
  ASSERT_TRUE(waitForSimTime(w, 0.3));
  w.runner().setPaused(true);
  QWindow* gl = nullptr;
  for (QWindow* win : QGuiApplication::allWindows()) {
    if (qobject_cast<QOpenGLWindow*>(win)) gl = win;
  }
  ASSERT_NE(gl, nullptr);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(gl));
  // X11 activates a clicked child window unless it says it takes no focus (QTest's click below
  // does not go through X11, so the flag is checked itself).
  EXPECT_TRUE(gl->flags().testFlag(Qt::WindowDoesNotAcceptFocus));
  QTest::mouseClick(gl, Qt::LeftButton, Qt::NoModifier, QPoint(40, 40));
  QTest::qWait(50);
  EXPECT_EQ(QApplication::focusWidget(), w.sceneView());
  EXPECT_NE(QGuiApplication::focusWindow(), gl);
  QTest::keyClick(QApplication::focusWidget(), Qt::Key_T);
  EXPECT_EQ(w.sceneView()->cameraMode(), ebba::widgets::CameraMode::Top);
  QTest::keyClick(QApplication::focusWidget(), Qt::Key_F);
  EXPECT_EQ(w.sceneView()->cameraMode(), ebba::widgets::CameraMode::Follow);
  QTest::qWait(200);

  const QRect view(w.sceneView()->mapTo(&w, QPoint(0, 0)), w.sceneView()->size());
  const QImage shot = w.screenshot();
  ASSERT_EQ(shot.size(), w.size() * shot.devicePixelRatio());
  EXPECT_GT(centreDifference(shot.copy(view)), 0.2);
  // The focus frame around the view (2 px above its top edge) is in the screenshot too.
  const QColor frame = shot.pixelColor(view.center().x(), view.top() - 2);
  EXPECT_LT(
      std::abs(frame.red() - 0x1f) + std::abs(frame.green() - 0x77) + std::abs(frame.blue() - 0xd4),
      60)
      << frame.name().toStdString();
  // Without the view drawn in, the same area is empty.
  EXPECT_LT(centreDifference(w.grab().toImage().copy(view)), 0.05);
}

TEST(StationWindow, WithoutOpenGlTheViewSaysSoAndTheStationRuns) {
  StationWindowOptions o;
  o.robot = "quadruped";
  o.track = "flat";
  o.gl = false;
  o.speed = 0.0;
  MainWindow w(o);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  EXPECT_FALSE(w.sceneView()->hasGl());
  ASSERT_TRUE(waitForSimTime(w, 0.3));
}

TEST(StationWindow, SensedPerceptionShowsTheMapAndTheRaysOnKeys) {
  StationWindowOptions o;
  o.robot = "hexapod";
  o.track = "drc";
  o.speed = 0.0;
  o.perception = ebba::app::Perception::Sensed;
  MainWindow w(o);
  w.resize(1024, 700);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  w.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&w));  // shortcuts go to the active window
  ASSERT_TRUE(w.mapAction()->isEnabled());
  ASSERT_TRUE(w.raysAction()->isEnabled());
  EXPECT_FALSE(w.mapAction()->isChecked());
  ASSERT_TRUE(waitForSimTime(w, 1.5));
  w.runner().setPaused(true);
  QTest::qWait(200);
  EXPECT_EQ(w.sceneView()->mapPatchesDrawn(), 0u);
  // The keys of the View menu: M the map, R the rays (to the window, as an operator types).
  QTest::keyClick(&w, Qt::Key_M);
  QTest::keyClick(&w, Qt::Key_R);
  EXPECT_TRUE(w.mapAction()->isChecked());
  EXPECT_TRUE(w.raysAction()->isChecked());
  EXPECT_TRUE(w.sceneView()->showMap());
  const auto snap = w.station().snapshot();
  ASSERT_TRUE(snap->map);
  EXPECT_GT(snap->map->patches.size(), 100u);
  // The overlay names the perception and the map's colour scale.
  QTRY_VERIFY_WITH_TIMEOUT(
      w.sceneView()->overlayLines().join('\n').contains("perception: sensed (truth pose)"), 3000);
  EXPECT_TRUE(w.sceneView()->overlayLines().join('\n').contains("(blue) to"));
  if (w.sceneView()->hasGl()) {
    QTRY_VERIFY_WITH_TIMEOUT(w.sceneView()->mapPatchesDrawn() == snap->map->patches.size(), 3000);
    EXPECT_GT(w.sceneView()->raysDrawn(), 600u);
  }
  QTest::keyClick(&w, Qt::Key_M);
  EXPECT_FALSE(w.sceneView()->showMap());
  if (w.sceneView()->hasGl()) {
    QTRY_VERIFY_WITH_TIMEOUT(w.sceneView()->mapPatchesDrawn() == 0u, 3000);
  }
}

TEST(StationWindow, GroundTruthPerceptionHasNoMapToShow) {
  StationWindowOptions o;
  o.robot = "hexapod";
  o.track = "flat";
  o.speed = 0.0;
  MainWindow w(o);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  EXPECT_FALSE(w.mapAction()->isEnabled());
  EXPECT_FALSE(w.raysAction()->isEnabled());
  EXPECT_TRUE(w.mapAction()->toolTip().contains("--perception sensed"));
  ASSERT_TRUE(waitForSimTime(w, 0.3));
  EXPECT_FALSE(w.station().snapshot()->map);
  EXPECT_FALSE(w.sceneView()->overlayLines().join('\n').contains("perception"));
}

int main(int argc, char** argv) {
  // Test discovery runs at build time, where there may be no display: listing needs no Qt.
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--gtest_list_tests") {
      ::testing::InitGoogleTest(&argc, argv);
      return RUN_ALL_TESTS();
    }
  }
  QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
