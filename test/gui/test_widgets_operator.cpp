// The panels as an operator meets them: stray keys and wheel turns change nothing, the drive
// keys work window-wide except in text fields, focus is visible, the overlay and the telemetry
// read well, the model slice and the case ranking say what they show, and everything fits a
// 1024x700 window. main() is in test_station_window.cpp.
#include <gtest/gtest.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_item.h>
#include <qwt_scale_div.h>
#include <qwt_text.h>

#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QHBoxLayout>
#include <QImage>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QListView>
#include <QMouseEvent>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSignalSpy>
#include <QSlider>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QToolButton>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <set>

#include "adaptation/prioritization.h"
#include "core/yaml_reader.h"
#include "widgets/behavior_panel.h"
#include "widgets/drive_control.h"
#include "widgets/input_safety.h"
#include "widgets/knowledge_panel.h"
#include "widgets/model_slice_plot.h"
#include "widgets/prioritization_panel.h"
#include "widgets/run_control.h"
#include "widgets/scene_view.h"
#include "widgets/score_board.h"
#include "widgets/telemetry_panel.h"
#include "widgets/telemetry_plot.h"

using ebba::control::BehaviorSchema;
using ebba::control::Param;
using namespace ebba::widgets;

namespace {

BehaviorSchema schema() {
  const char* yaml = R"(
body_rot_roll: [-0.2, 0.2, 0.0]
body_rot_pitch: [-0.3, 0.3, 0.0]
body_rot_yaw: [-0.2, 0.2, 0.0]
body_shift_x: [-0.1, 0.1, 0.0]
body_shift_y: [-0.1, 0.1, 0.0]
body_shift_z: [0.12, 0.3, 0.22]
com_cpg_scale: [0.0, 1.0, 0.0]
phase_shift: [0.0, 1.0, 0.0]
phase_shortage: [0.0, 0.9, 0.0]
step_length_x: [-0.25, 0.25, 0.0]
step_length_y: [-0.15, 0.15, 0.0]
step_length_z: [0.02, 0.2, 0.08]
step_base_x: [0.55, 0.85, 0.7]
step_base_y: [0.65, 1.0, 0.82]
t_cycle: [1.0, 6.0, 2.0]
t_down: [0.02, 0.3, 0.1]
t_lift: [0.02, 0.3, 0.1]
t_shift: [0.05, 0.8, 0.3]
turn_rate: [-0.35, 0.35, 0.0]
)";
  return BehaviorSchema::fromYaml(ebba::YamlNode::loadString(yaml, "test_schema"));
}

// Shows w, makes it the active window (keyboard focus needs one) and waits for both.
bool showActive(QWidget* w) {
  w->show();
  if (!QTest::qWaitForWindowExposed(w)) return false;
  QApplication::setActiveWindow(w);
  w->activateWindow();
  return QTest::qWaitForWindowActive(w);
}

// A wheel turn (one notch, down = negative) delivered as Qt delivers it, so that it can
// propagate to the parents.
void wheel(QWidget* w, int delta) {
  const QPoint pos = w->rect().center();
  QWheelEvent e(pos, w->mapToGlobal(pos), QPoint(), QPoint(0, delta), Qt::NoButton, Qt::NoModifier,
                Qt::NoScrollPhase, false);
  QApplication::sendEvent(w, &e);
}

void moveWithButton(QWidget* w, const QPoint& pos) {
  QMouseEvent move(QEvent::MouseMove, pos, w->mapToGlobal(pos), Qt::NoButton, Qt::LeftButton,
                   Qt::NoModifier);
  QApplication::sendEvent(w, &move);
}

// Records the keys that reach it (what a window's keyPressEvent would get).
class KeyCatcher : public QWidget {
 public:
  std::vector<int> keys;

 protected:
  void keyPressEvent(QKeyEvent* e) override { keys.push_back(e->key()); }
};

int countColour(const QImage& image, const QColor& colour) {
  const QRgb want = colour.rgb() & 0xffffff;
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    const QRgb* line = reinterpret_cast<const QRgb*>(image.constScanLine(y));
    for (int x = 0; x < image.width(); ++x) n += (line[x] & 0xffffff) == want;
  }
  return n;
}

}  // namespace

// --- keyboard and mouse safety ------------------------------------------------------------

TEST(OperatorSafety, RunControlCombosIgnoreArrowsLettersAndTheWheel) {
  KeyCatcher window;
  auto* layout = new QVBoxLayout(&window);
  auto* run = new RunControl;
  layout->addWidget(run);
  run->setRobots({"hexapod", "quadruped"}, "hexapod");
  QSignalSpy mode(run, &RunControl::modeChanged);
  QSignalSpy speed(run, &RunControl::speedChanged);
  QSignalSpy robot(run, &RunControl::robotSelected);
  QComboBox* mode_combo = run->modeCombo();
  QTest::keyClick(mode_combo, Qt::Key_Down);
  QTest::keyClick(mode_combo, Qt::Key_PageDown);
  QTest::keyClick(mode_combo, Qt::Key_A);  // would select "Autonomous ..." by keyboard search
  wheel(mode_combo, -120);
  EXPECT_EQ(mode.count(), 0);
  EXPECT_EQ(run->mode(), RunControl::Mode::Manual);
  run->setSpeed(2.0);
  QTest::keyClick(run->speedCombo(), Qt::Key_Up);
  QTest::keyClick(run->speedCombo(), Qt::Key_Home);
  wheel(run->speedCombo(), 120);
  EXPECT_EQ(speed.count(), 0);
  EXPECT_DOUBLE_EQ(run->speed(), 2.0);
  QTest::keyClick(run->robotCombo(), Qt::Key_Down);
  EXPECT_EQ(robot.count(), 0);
  EXPECT_EQ(run->robotCombo()->currentText(), "hexapod");
  // The keys went on to the window (which drives with them).
  EXPECT_EQ(window.keys, (std::vector<int>{Qt::Key_Down, Qt::Key_PageDown, Qt::Key_A, Qt::Key_Up,
                                           Qt::Key_Home, Qt::Key_Down}));

  // Buttons: a click never leaves the focus on them (Space is the drive's stop).
  for (const char* name : {"runPause", "runStep", "runResetToPath", "runLearning"}) {
    auto* b = run->findChild<QAbstractButton*>(name);
    ASSERT_NE(b, nullptr) << name;
    EXPECT_EQ(b->focusPolicy(), Qt::TabFocus) << name;
  }
  // The popup still opens from the keyboard (F4) and still changes the mode when used.
  ASSERT_TRUE(showActive(&window));
  mode_combo->setFocus();
  QTest::keyClick(mode_combo, Qt::Key_F4);
  QTRY_VERIFY_WITH_TIMEOUT(mode_combo->view()->isVisible(), 2000);
  mode_combo->hidePopup();
  mode_combo->setCurrentIndex(1);
  emit mode_combo->activated(1);
  EXPECT_EQ(mode.count(), 1);
}

TEST(OperatorSafety, WheelScrollsTheBehaviorPanelInsteadOfEditing) {
  BehaviorPanel panel;
  panel.setSchema(schema());
  panel.resize(620, 420);  // short: the rows scroll
  ASSERT_TRUE(showActive(&panel));
  auto* scroll = panel.findChild<QScrollArea*>("behaviorScroll");
  ASSERT_NE(scroll, nullptr);
  ASSERT_GT(scroll->verticalScrollBar()->maximum(), 0);
  QSignalSpy edited(&panel, &BehaviorPanel::behaviorEdited);
  const int t_cycle = static_cast<int>(Param::t_cycle);
  QSlider* slider = panel.slider(t_cycle);
  QDoubleSpinBox* spin = panel.spinBox(t_cycle);
  const int before = slider->value();
  const double spin_before = spin->value();
  wheel(slider, -120);
  wheel(spin, -120);
  EXPECT_EQ(slider->value(), before);
  EXPECT_DOUBLE_EQ(spin->value(), spin_before);
  EXPECT_EQ(edited.count(), 0);
  EXPECT_GT(scroll->verticalScrollBar()->value(), 0);  // the panel scrolled instead
  EXPECT_FALSE(slider->hasFocus());                    // and the wheel gave no focus

  // Focused (clicked or tabbed to), the slider takes the wheel as before.
  scroll->verticalScrollBar()->setValue(0);
  slider->setFocus();
  ASSERT_TRUE(slider->hasFocus());
  wheel(slider, 120);
  EXPECT_NE(slider->value(), before);
  EXPECT_EQ(edited.count(), 1);
}

TEST(OperatorSafety, PrioritizationWeightsIgnoreTheWheelUnlessFocused) {
  PrioritizationPanel panel;
  QSignalSpy changed(&panel, &PrioritizationPanel::prioritizationChanged);
  wheel(panel.slider(0), -120);
  wheel(panel.spinBox(5), 120);
  wheel(panel.presetCombo(), -120);
  EXPECT_EQ(changed.count(), 0);
  EXPECT_EQ(panel.currentPreset(), "path_following");
}

TEST(OperatorSafety, DriveKeysWorkWindowWideExceptWhileTyping) {
  QWidget window;
  auto* layout = new QHBoxLayout(&window);
  auto* edit = new QLineEdit;
  auto* spin = new QDoubleSpinBox;
  auto* button = new QPushButton("Pause");
  auto* drive = new DriveControl;
  layout->addWidget(edit);
  layout->addWidget(spin);
  layout->addWidget(button);
  layout->addWidget(drive);
  tabFocusOnlyButtons(&window);
  drive->setMaxima(0.2, 0.1, 12.0);
  drive->routeKeysFrom(&window);
  ASSERT_TRUE(showActive(&window));
  QSignalSpy command(drive, &DriveControl::velocityCommand);
  QSignalSpy armed(drive, &DriveControl::armedChanged);
  auto* armed_label = drive->findChild<QLabel*>("driveArmed");
  ASSERT_NE(armed_label, nullptr);

  // After typing a number into a spin box, W drives (letters are no input there) ...
  spin->setFocus();
  QTest::keyClicks(spin, "0.5");
  EXPECT_TRUE(drive->isArmed());
  EXPECT_TRUE(armed_label->text().contains("armed")) << armed_label->text().toStdString();
  QTest::keyPress(QApplication::focusWidget(), Qt::Key_W);
  ASSERT_GE(command.count(), 1);
  EXPECT_DOUBLE_EQ(drive->vx(), 0.2);
  QTest::keyRelease(QApplication::focusWidget(), Qt::Key_W);
  EXPECT_DOUBLE_EQ(drive->vx(), 0.0);
  // ... while its arrows stay the spin box's.
  const int sent = command.count();
  const double value = spin->value();
  QTest::keyClick(QApplication::focusWidget(), Qt::Key_Up);
  EXPECT_GT(spin->value(), value);
  EXPECT_EQ(command.count(), sent);

  // Typing in a text field: W is a letter, the drive is off and says why.
  edit->setFocus();
  EXPECT_FALSE(drive->isArmed());
  EXPECT_TRUE(armed_label->text().contains("typing")) << armed_label->text().toStdString();
  QTest::keyClick(edit, Qt::Key_W);
  EXPECT_EQ(edit->text(), "w");
  EXPECT_EQ(command.count(), sent);
  EXPECT_GE(armed.count(), 2);

  // A key held when the focus moves into a text field stops the robot (its release would be
  // typed there).
  spin->setFocus();
  QTest::keyPress(QApplication::focusWidget(), Qt::Key_D);
  EXPECT_DOUBLE_EQ(drive->vy(), -0.1);
  edit->setFocus();
  EXPECT_DOUBLE_EQ(drive->vy(), 0.0);

  // Space stops, also over a button tabbed to, and does not press the button.
  QSignalSpy stopped(drive, &DriveControl::stopRequested);
  QSignalSpy clicked(button, &QPushButton::clicked);
  button->setFocus();
  QTest::keyClick(button, Qt::Key_Space);
  EXPECT_EQ(stopped.count(), 1);
  EXPECT_EQ(clicked.count(), 0);

  // The helpers the window can use itself.
  EXPECT_TRUE(DriveControl::isTextEditing(edit));
  EXPECT_FALSE(DriveControl::isTextEditing(spin));
  EXPECT_FALSE(DriveControl::isTextEditing(spin->findChild<QLineEdit*>()));
  EXPECT_FALSE(DriveControl::isTextEditing(button));
  EXPECT_FALSE(DriveControl::isTextEditing(nullptr));
  QComboBox editable;
  editable.setEditable(true);
  EXPECT_TRUE(DriveControl::isTextEditing(&editable));
  EXPECT_TRUE(DriveControl::focusNeedsKey(spin, Qt::Key_Up));
  EXPECT_FALSE(DriveControl::focusNeedsKey(spin, Qt::Key_W));
  EXPECT_TRUE(DriveControl::focusNeedsKey(edit, Qt::Key_Space));
  QKeyEvent w(QEvent::KeyPress, Qt::Key_Q, Qt::NoModifier);
  QKeyEvent x(QEvent::KeyPress, Qt::Key_X, Qt::NoModifier);
  EXPECT_TRUE(drive->handleKey(&w));
  EXPECT_DOUBLE_EQ(drive->vrot(), 12.0);
  EXPECT_FALSE(drive->handleKey(&x));
}

TEST(OperatorSafety, FocusFrameFollowsTheFocus) {
  QWidget window;
  auto* layout = new QVBoxLayout(&window);
  auto* a = new QLineEdit;
  auto* b = new QDoubleSpinBox;
  layout->addWidget(a);
  layout->addWidget(b);
  window.resize(300, 120);
  FocusHighlight* frame = FocusHighlight::install(&window);
  EXPECT_EQ(FocusHighlight::install(&window), frame);  // one per window
  ASSERT_TRUE(showActive(&window));
  a->setFocus();
  EXPECT_EQ(frame->target(), a);
  EXPECT_TRUE(frame->isVisible());
  const QRect a_rect(a->mapTo(&window, QPoint(0, 0)), a->size());
  EXPECT_TRUE(frame->geometry().contains(a_rect)) << "frame around the focused field";
  b->setFocus();
  EXPECT_TRUE(frame->target() == b || b->isAncestorOf(frame->target()));
  const QRect b_rect(b->mapTo(&window, QPoint(0, 0)), b->size());
  EXPECT_TRUE(frame->geometry().contains(b_rect));
  EXPECT_FALSE(frame->geometry().intersects(a_rect.adjusted(4, 4, -4, -4)));
  b->clearFocus();
  EXPECT_FALSE(frame->isVisible());

  // A window showing a panel gets its frame without asking.
  QWidget station;
  auto* l = new QVBoxLayout(&station);
  l->addWidget(new RunControl);
  station.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&station));
  EXPECT_NE(station.findChild<FocusHighlight*>("focusHighlight"), nullptr);
}

// --- overlay ------------------------------------------------------------------------------

TEST(OperatorOverlay, StatusLinesSpeedFpsCameraAndRecording) {
  SceneView view(nullptr, false);
  OverlayStatus s;
  s.time_s = 12.345;
  s.requested_speed = 2.0;
  s.achieved_speed = 1.93;
  s.fps = 58.4;
  s.mode = "manual";
  s.paused = true;
  s.recording = true;
  s.stored = 17;
  s.notes << "case 4 of 12";
  view.setOverlayStatus(s);
  const QString text = view.overlayLines().join('\n');
  // Paused: the time to the millisecond, no achieved speed (it would read 0).
  EXPECT_TRUE(text.contains("t 12.345 s")) << text.toStdString();
  EXPECT_TRUE(text.contains("PAUSED"));
  EXPECT_TRUE(text.contains("requested × 2.00")) << text.toStdString();
  EXPECT_FALSE(text.contains("achieved")) << text.toStdString();
  s.paused = false;
  view.setOverlayStatus(s);
  const QString running = view.overlayLines().join('\n');
  EXPECT_TRUE(running.contains("t 12.35 s")) << running.toStdString();
  EXPECT_FALSE(running.contains("PAUSED"));
  EXPECT_TRUE(running.contains("achieved × 1.93")) << running.toStdString();
  s.paused = true;
  EXPECT_TRUE(text.contains("58 fps")) << text.toStdString();
  EXPECT_TRUE(text.contains("camera: follow"));
  EXPECT_EQ(view.overlayLines().last(), "case 4 of 12");
  EXPECT_GE(view.overlayLines().size(), 4);
  EXPECT_TRUE(view.overlayBadge().contains("●"));
  EXPECT_TRUE(view.overlayBadge().contains("17 stored"));
  s.recording = false;
  s.requested_speed = 0.0;
  view.setOverlayStatus(s);
  EXPECT_FALSE(view.overlayBadge().contains("●"));
  EXPECT_TRUE(view.overlayLines().join('\n').contains("as fast as possible"));
  // A vector font (fonts-dejavu-core, in ebba.sh PACKAGES), not OSG's bitmap fallback.
  EXPECT_TRUE(SceneView::overlayFontFile().endsWith(".ttf"))
      << SceneView::overlayFontFile().toStdString();
}

TEST(OperatorOverlay, LongLinesWrapInsideTheView) {
  if (!SceneView::openGlAvailable()) GTEST_SKIP() << "no OpenGL here";
  SceneView view;
  view.resize(360, 300);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  view.setOverlayText(
      "a very long status line that is far wider than this narrow view could ever show in one "
      "line\nsecond line");
  QImage image;
  QTRY_VERIFY_WITH_TIMEOUT(!(image = view.grabView()).isNull() && view.framesRendered() > 1, 3000);
  QTest::qWait(250);  // the overlay is applied at most every 100 ms
  image = view.grabView().convertToFormat(QImage::Format_RGB32);
  ASSERT_FALSE(image.isNull());
  if (qEnvironmentVariableIsSet("EBBA_TEST_SAVE")) image.save("/tmp/overlay_test.png");
  // The dark box with white text is there (top left) ...
  int dark = 0, white = 0;
  for (int y = 0; y < image.height() / 2; ++y) {
    for (int x = 0; x < image.width() / 2; ++x) {
      const QColor c = image.pixelColor(x, y);
      dark += c.lightness() < 110;
      white += c.lightness() > 190;
    }
  }
  EXPECT_GT(dark, 500);
  EXPECT_GT(white, 100);
  // ... and ends before the right edge: the long line wrapped instead of running off.
  const QColor clear(199, 214, 229);
  for (int y = 0; y < 60; ++y) {
    const QColor c = image.pixelColor(image.width() - 3, y);
    EXPECT_LT(std::abs(c.red() - clear.red()) + std::abs(c.blue() - clear.blue()), 30)
        << "row " << y;
  }
}

TEST(OperatorOverlay, TheTextHasNoColouredFringes) {
  if (!SceneView::openGlAvailable()) GTEST_SKIP() << "no OpenGL here";
  // White text on a grey box over a pale sky: every pixel there is nearly grey. The glyphs'
  // soft edges must blend colour only; with the framebuffer's alpha blended below 1 there, Qt
  // composed them (as in the window and its screenshots) into yellow and red fringes.
  SceneView view;
  view.resize(480, 300);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  view.setOverlayText("t 12.345 s   mode: manual   PAUSED\nspeed: requested as fast as possible");
  QTRY_VERIFY_WITH_TIMEOUT(view.framesRendered() > 1, 3000);
  QTest::qWait(250);  // the overlay is applied at most every 100 ms
  const QImage img = view.grabWithView().convertToFormat(QImage::Format_RGB32);
  ASSERT_FALSE(img.isNull());
  int white = 0, coloured = 0;
  for (int y = 0; y < 50; ++y) {
    for (int x = 0; x < img.width() / 2; ++x) {
      const QColor c = img.pixelColor(x, y);
      white += c.lightness() > 190;
      coloured += c.hsvSaturation() > 100 && c.value() > 80;
    }
  }
  EXPECT_GT(white, 100);  // the text is there
  EXPECT_EQ(coloured, 0);
}

TEST(OperatorOverlay, TheRecordingBadgeNeverCoversAStatusLine) {
  if (!SceneView::openGlAvailable()) GTEST_SKIP() << "no OpenGL here";
  OverlayStatus s;
  s.time_s = 25.0;
  s.mode = "autonomous case-based";
  s.paused = true;
  s.recording = true;
  s.stored = 311;
  auto reddish = [](const QImage& img, const QRect& r) {
    int n = 0;
    for (int y = r.top(); y <= r.bottom(); ++y) {
      for (int x = r.left(); x <= r.right(); ++x) {
        const QColor c = img.pixelColor(x, y);
        n += c.red() > 180 && c.green() < 140 && c.blue() < 140;
      }
    }
    return n;
  };
  for (const int width : {440, 1200}) {
    SceneView view;
    view.resize(width, 400);
    view.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
    view.setOverlayStatus(s);
    QTRY_VERIFY_WITH_TIMEOUT(view.framesRendered() > 1, 3000);
    QTest::qWait(250);  // the overlay is applied at most every 100 ms
    const QImage img = view.grabView().convertToFormat(QImage::Format_RGB32);
    ASSERT_FALSE(img.isNull());
    const int w = img.width(), h = img.height();
    const QRect topRight(w - 200, 0, 200, 50), bottomRight(w - 200, h - 50, 200, 50);
    if (width == 440) {
      // The lines reach across a narrow view: the badge (red, recording) goes to the bottom.
      EXPECT_FALSE(view.badgeBesideLines());
      EXPECT_GT(reddish(img, bottomRight), 20);
      EXPECT_EQ(reddish(img, topRight), 0);
    } else {
      EXPECT_TRUE(view.badgeBesideLines());
      EXPECT_GT(reddish(img, topRight), 20);
      EXPECT_EQ(reddish(img, bottomRight), 0);
    }
  }
}

TEST(OperatorOverlay, MapHeightColourRunsFromBlueToRed) {
  const auto low = mapHeightColour(0.0f, 0.0f, 1.0f);
  const auto high = mapHeightColour(1.0f, 0.0f, 1.0f);
  const auto mid = mapHeightColour(0.5f, 0.0f, 1.0f);
  EXPECT_GT(low.b, 0.8f);
  EXPECT_LT(low.r, 0.3f);
  EXPECT_GT(high.r, 0.8f);
  EXPECT_LT(high.b, 0.3f);
  EXPECT_GT(mid.g, 0.7f);
  EXPECT_LT(mid.r, 0.4f);
  // Beyond the range clamps; a flat map and a NaN are mid-scale, never black or garbage.
  const auto below = mapHeightColour(-5.0f, 0.0f, 1.0f);
  EXPECT_FLOAT_EQ(below.b, low.b);
  const auto flat = mapHeightColour(0.2f, 0.2f, 0.2f);
  EXPECT_FLOAT_EQ(flat.g, mid.g);
  const auto nan = mapHeightColour(NAN, 0.0f, 1.0f);
  EXPECT_FLOAT_EQ(nan.g, mid.g);
  // Higher is redder throughout.
  float last = -1.0f;
  for (int i = 0; i <= 20; ++i) {
    const auto c = mapHeightColour(i / 20.0f, 0.0f, 1.0f);
    EXPECT_GE(c.r - c.b, last - 1e-6f) << i;
    last = c.r - c.b;
  }
}

TEST(OperatorOverlay, SensedMapAndRaysAreDrawnOnlyWhenAskedFor) {
  if (!SceneView::openGlAvailable()) GTEST_SKIP() << "no OpenGL here";
  auto terrain = std::make_shared<std::vector<ebba::sim::Shape>>();
  ebba::sim::Shape ground;
  ground.kind = ebba::sim::ShapeKind::Plane;
  ground.size = {20, 20, 0};
  ground.color = {0.5f, 0.5f, 0.5f, 1.0f};
  terrain->push_back(ground);
  // A 30 x 30 map around the robot: the near half low (blue), the far half high (red).
  auto map = std::make_shared<ebba::sim::MapOverlay>();
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) {
      map->patches.emplace_back(-1.2f + 0.08f * i, -1.2f + 0.08f * j, i < 15 ? 0.0f : 0.001f);
    }
  }
  map->cells = map->patches.size();
  map->z_min = 0.0f;
  map->z_max = 0.001f;
  auto rays = std::make_shared<ebba::sim::RayOverlay>();
  ebba::sim::RayOverlay::Scan scan;
  scan.sensor = "laser";
  scan.origin = {0.0f, 0.0f, 0.3f};
  for (int k = 0; k < 40; ++k) {
    scan.ends.emplace_back(1.0f, -0.5f + 0.025f * k, 0.0f);
    scan.hit.push_back(k % 2);
  }
  rays->scans.push_back(scan);
  auto snapshot = std::make_shared<ebba::sim::Snapshot>();
  snapshot->terrain = terrain;
  snapshot->map = map;
  snapshot->rays = rays;
  SceneView view;
  view.resize(400, 300);
  view.setCameraMode(CameraMode::Top);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  view.setSnapshot(snapshot);
  auto count = [&](auto pred) {
    const QImage image = view.grabView().convertToFormat(QImage::Format_RGB32);
    int n = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) n += pred(image.pixelColor(x, y));
    }
    return n;
  };
  auto red = [](const QColor& c) { return c.red() > 180 && c.green() < 80 && c.blue() < 80; };
  auto blue = [](const QColor& c) { return c.blue() > 180 && c.red() < 80 && c.green() < 120; };
  QTRY_VERIFY_WITH_TIMEOUT(view.framesRendered() > 1, 3000);
  EXPECT_EQ(view.mapPatchesDrawn(), 0u);
  EXPECT_EQ(view.raysDrawn(), 0u);
  const int redBefore = count(red), blueBefore = count(blue);
  view.setShowMap(true);
  QTRY_VERIFY_WITH_TIMEOUT(view.mapPatchesDrawn() == 900u, 3000);
  QTest::qWait(100);
  const int redMap = count(red), blueMap = count(blue);
  EXPECT_GT(redMap, redBefore + 2000) << "the high half is drawn red";
  EXPECT_GT(blueMap, blueBefore + 2000) << "the low half is drawn blue";
  view.setShowRays(true);
  QTRY_VERIFY_WITH_TIMEOUT(view.raysDrawn() == 40u, 3000);
  view.setShowMap(false);
  view.setShowRays(false);
  QTRY_VERIFY_WITH_TIMEOUT(view.mapPatchesDrawn() == 0u && view.raysDrawn() == 0u, 3000);
  QTest::qWait(100);
  EXPECT_LT(count(red), redBefore + 200);
  // A snapshot without overlays (ground-truth perception) draws none even when asked.
  auto plain = std::make_shared<ebba::sim::Snapshot>(*snapshot);
  plain->map.reset();
  plain->rays.reset();
  view.setShowMap(true);
  view.setSnapshot(plain);
  QTest::qWait(200);
  EXPECT_EQ(view.mapPatchesDrawn(), 0u);
}

TEST(OperatorOverlay, BrickFieldIsDrawnInAFewBatches) {
  if (!SceneView::openGlAvailable()) GTEST_SKIP() << "no OpenGL here";
  // A DRC-like brick field: 16 x 16 red bricks of 0.39 m, plus a ground plane.
  auto terrain = std::make_shared<std::vector<ebba::sim::Shape>>();
  ebba::sim::Shape ground;
  ground.kind = ebba::sim::ShapeKind::Plane;
  ground.size = {20, 20, 0};
  terrain->push_back(ground);
  for (int i = 0; i < 16; ++i) {
    for (int j = 0; j < 16; ++j) {
      ebba::sim::Shape brick;
      brick.kind = ebba::sim::ShapeKind::Box;
      brick.size = {0.39, 0.39, 0.1 + 0.01 * ((i + j) % 3)};
      brick.position = {-3.0 + 0.4 * i, -3.0 + 0.4 * j, 0.05};
      brick.color = {0.85f, 0.1f, 0.1f, 1.0f};
      terrain->push_back(brick);
    }
  }
  auto snapshot = std::make_shared<ebba::sim::Snapshot>();
  snapshot->terrain = terrain;
  snapshot->base_position = {0, 0, 0.2};
  snapshot->contact_points = {{0.1, 0.1, 0.1}, {-0.1, 0.1, 0.1}, {0.1, -0.1, 0.1}};
  snapshot->support_polygon = snapshot->contact_points;
  SceneView view;
  view.resize(400, 300);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  view.setSnapshot(snapshot);
  QImage image;
  QTRY_VERIFY_WITH_TIMEOUT(view.framesRendered() > 1, 3000);
  image = view.grabView().convertToFormat(QImage::Format_RGB32);
  // 256 bricks in 3 m tiles: a handful of batches (plus the ground), not 257.
  EXPECT_GE(view.terrainBatches(), 2);
  EXPECT_LE(view.terrainBatches(), 10);
  int red = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      red += c.red() > 100 && c.green() < 70 && c.blue() < 70;
    }
  }
  EXPECT_GT(red, image.width() * image.height() / 10) << "the merged bricks are drawn";
}

// --- telemetry ----------------------------------------------------------------------------

std::vector<FeatureSpec> performanceLike() {
  return {{"velocity_x", "m/s", 0, 0.2},
          {"velocity_y", "m/s", -0.1, 0.1},
          {"velocity_rot", "deg/s", -10, 10},
          {"dsa", "deg", 0, 90},
          {"power", "W", 0, 200},
          {"ssm", "m", 0, 0.3}};
}

TEST(OperatorTelemetry, OnePlotPerUnitWithLabelsLegendAndOwnColours) {
  TelemetryPlot plot;
  plot.setSeries(performanceLike(), 1000);
  ASSERT_EQ(plot.plotCount(), 5);  // m/s, deg/s, deg, W, m
  EXPECT_EQ(plot.groupOf(0), plot.groupOf(1));
  EXPECT_NE(plot.groupOf(0), plot.groupOf(4));
  EXPECT_EQ(plot.unitOf(plot.groupOf(4)), "W");
  EXPECT_TRUE(plot.unitPlot(plot.groupOf(0))->axisTitle(QwtPlot::yLeft).text().contains("m/s"));
  EXPECT_EQ(plot.unitPlot(plot.groupOf(4))->axisTitle(QwtPlot::yLeft).text(), "[W]");
  for (int g = 0; g < plot.plotCount(); ++g) {
    EXPECT_EQ(plot.unitPlot(g)->itemList(QwtPlotItem::Rtti_PlotLegend).size(), 1) << g;
  }
  // The velocities get their own y range, not the power's 45..110 W.
  for (int i = 0; i < 50; ++i) {
    const double t = 0.1 * i;
    plot.addSample(t, {0.1 + 0.01 * std::sin(t), 0.0, 2.0, 56.0, 45.0 + i, 0.1});
  }
  plot.redraw();
  const QwtInterval vy = plot.unitPlot(plot.groupOf(0))->axisInterval(QwtPlot::yLeft);
  EXPECT_LT(vy.width(), 1.0);

  // Many series of one unit: no colour twice in that plot.
  std::vector<FeatureSpec> many;
  for (int i = 0; i < 24; ++i) many.push_back({"p" + std::to_string(i), "m", 0, 1});
  plot.setSeries(many, 10);
  ASSERT_EQ(plot.plotCount(), 1);
  std::set<QRgb> colours;
  for (int i = 0; i < 24; ++i) colours.insert(plot.seriesColour(i).rgb());
  EXPECT_EQ(colours.size(), 24u);
}

TEST(OperatorTelemetry, PanZoomAndHoverReadoutShareTheTimeAxis) {
  TelemetryPlot plot;
  plot.setSeries(performanceLike(), 1000);
  for (int i = 0; i < 300; ++i) plot.addSample(0.1 * i, {0.01 * i, 0, 1, 2, 3, 4});
  plot.resize(1000, 500);
  plot.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&plot));
  plot.redraw();
  EXPECT_TRUE(plot.isLive());
  QwtPlot* a = plot.unitPlot(0);
  QwtPlot* b = plot.unitPlot(3);
  EXPECT_NEAR(a->axisInterval(QwtPlot::xBottom).maxValue(), 29.9, 1e-9);

  // Dragging one plot pans the time of all of them and leaves the live view.
  QWidget* canvas = a->canvas();
  const QPoint start = canvas->rect().center();
  QTest::mousePress(canvas, Qt::LeftButton, Qt::NoModifier, start);
  for (int dx = 20; dx <= 200; dx += 20) moveWithButton(canvas, start + QPoint(dx, 0));
  QTest::mouseRelease(canvas, Qt::LeftButton, Qt::NoModifier, start + QPoint(200, 0));
  EXPECT_FALSE(plot.isLive());
  const QwtInterval xa = a->axisInterval(QwtPlot::xBottom);
  EXPECT_LT(xa.maxValue(), 29.0);  // dragged right: earlier data
  EXPECT_NEAR(b->axisInterval(QwtPlot::xBottom).minValue(), xa.minValue(), 1e-9);
  EXPECT_NEAR(b->axisInterval(QwtPlot::xBottom).maxValue(), xa.maxValue(), 1e-9);
  // New data does not move the chosen range.
  plot.addSample(30.0, {0.3, 0, 1, 2, 3, 4});
  plot.redraw();
  EXPECT_NEAR(a->axisInterval(QwtPlot::xBottom).maxValue(), xa.maxValue(), 1e-9);

  plot.setTimeRange(5.0, 6.0);  // a zoom
  EXPECT_NEAR(b->axisInterval(QwtPlot::xBottom).width(), 1.0, 1e-9);
  plot.resetZoom();
  EXPECT_TRUE(plot.isLive());
  EXPECT_NEAR(a->axisInterval(QwtPlot::xBottom).maxValue(), 30.0, 1e-9);

  // Hover: the nearest sample's time and the group's values with units.
  const QString readout = plot.readoutAt(plot.groupOf(0), 10.04);
  EXPECT_TRUE(readout.contains("t = 10.00 s")) << readout.toStdString();
  EXPECT_TRUE(readout.contains("velocity_x: 1 m/s")) << readout.toStdString();
  EXPECT_TRUE(readout.contains("velocity_y: 0 m/s"));
  EXPECT_FALSE(readout.contains("power"));

  // The shown span is selectable.
  auto* span = plot.findChild<QComboBox*>("telemetryWindow");
  ASSERT_NE(span, nullptr);
  const int ten = span->findText("10 s");
  ASSERT_GE(ten, 0);
  span->setCurrentIndex(ten);
  emit span->activated(ten);
  EXPECT_DOUBLE_EQ(plot.timeWindow(), 10.0);
  plot.redraw();
  EXPECT_NEAR(a->axisInterval(QwtPlot::xBottom).width(), 10.0, 1e-9);
}

TEST(OperatorTelemetry, CsvHoldsTheWholeHistoryAndPngHasTheLegend) {
  QTemporaryDir dir;
  TelemetryPlot plot;
  plot.setSeries(performanceLike(), 500);
  plot.setTimeWindow(10.0);
  // An empty plot: the only coloured pixels in its PNG are the legend's.
  const QString empty_png = dir.filePath("empty.png");
  QString error;
  ASSERT_TRUE(plot.exportPng(empty_png, &error)) << error.toStdString();
  const QImage legend(empty_png);
  ASSERT_FALSE(legend.isNull());
  for (int i = 0; i < 6; ++i) EXPECT_GT(countColour(legend, plot.seriesColour(i)), 20) << i;

  for (int i = 0; i < 400; ++i) plot.addSample(0.1 * i, {1.0 * i, 0, 0, 0, 0, 0});
  const QString csv = dir.filePath("t.csv");
  ASSERT_TRUE(plot.exportCsv(csv, &error)) << error.toStdString();
  QFile f(csv);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly | QIODevice::Text));
  const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
  ASSERT_EQ(lines.size(), 401);  // 40 s held, not the 10 s shown
  EXPECT_TRUE(lines[0].startsWith("t [s],velocity_x [m/s],velocity_y [m/s]"));
  EXPECT_EQ(lines[1].section(',', 0, 1), "0,0");
  EXPECT_EQ(lines.last().section(',', 0, 1), "39.9,399");
}

TEST(OperatorTelemetry, PanelTabsSplitByUnit) {
  TelemetryPanel panel;
  panel.setSeries(TelemetryPanel::Group::Performance, performanceLike(), 100);
  EXPECT_EQ(panel.plot(TelemetryPanel::Group::Performance)->plotCount(), 5);
}

// --- model slice, prioritization, ranking ----------------------------------------------------

TEST(OperatorKnowledge, ModelSliceSelectorsSignalAndExperiencesAreDrawn) {
  KnowledgePanel panel;
  panel.setFeatures({}, performanceLike());
  ModelSlicePlot* slice = panel.modelSlice();
  EXPECT_GE(slice->minimumSize().height(), 160);
  EXPECT_GE(slice->sizeHint().height(), 300);
  QComboBox* param = slice->parameterCombo();
  QComboBox* feature = slice->featureCombo();
  EXPECT_EQ(param->count(), ebba::control::kBehaviorSize);
  EXPECT_EQ(slice->parameter(), static_cast<int>(Param::t_cycle));
  EXPECT_EQ(feature->count(), 6);
  EXPECT_EQ(slice->feature(), 0);
  QSignalSpy spy(slice, &ModelSlicePlot::selectionChanged);
  QSignalSpy features(slice, &ModelSlicePlot::featureChanged);
  feature->setCurrentIndex(4);
  emit feature->activated(4);
  ASSERT_EQ(spy.count(), 1);
  EXPECT_EQ(spy.last().at(0).toInt(), static_cast<int>(Param::t_cycle));
  EXPECT_EQ(spy.last().at(1).toInt(), 4);
  EXPECT_EQ(features.count(), 1);
  param->setCurrentIndex(2);
  emit param->activated(2);
  EXPECT_EQ(spy.last().at(0).toInt(), 2);
  slice->setSelection(5, 1);  // display only
  EXPECT_EQ(spy.count(), 2);
  EXPECT_EQ(slice->parameter(), 5);

  auto experiencesCurve = [slice]() -> QwtPlotCurve* {
    for (QwtPlotItem* item : slice->itemList(QwtPlotItem::Rtti_PlotCurve)) {
      if (item->title().text().startsWith("experiences")) return static_cast<QwtPlotCurve*>(item);
    }
    return nullptr;
  };
  ASSERT_NE(experiencesCurve(), nullptr);
  EXPECT_FALSE(experiencesCurve()->testItemAttribute(QwtPlotItem::Legend));  // none yet
  slice->setSlice("t_cycle [s]", "power [W]", {1, 2, 3}, {50, 60, 70}, {1, 2, 3});
  slice->setObservations({1.5, 2.5, NAN}, {55, 64, 1});
  EXPECT_EQ(slice->observationCount(), 2);
  EXPECT_TRUE(experiencesCurve()->testItemAttribute(QwtPlotItem::Legend));
}

TEST(OperatorKnowledge, AccuracyPresetMatchesTheAdaptationLayer) {
  PrioritizationPanel panel;
  ASSERT_GT(panel.presetCombo()->findText("accuracy"), 0);
  QSignalSpy spy(&panel, &PrioritizationPanel::prioritizationChanged);
  ASSERT_TRUE(panel.selectPreset("accuracy"));
  ASSERT_EQ(spy.count(), 1);
  // Every preset of the adaptation layer, with the same weights.
  const auto builtin = PrioritizationPanel::builtinPresets();
  for (const std::string& name : ebba::adaptation::Prioritization::presetNames()) {
    const auto it = std::find_if(builtin.begin(), builtin.end(),
                                 [&](const auto& p) { return p.name.toStdString() == name; });
    ASSERT_NE(it, builtin.end()) << name;
    const auto w = ebba::adaptation::Prioritization::preset(name).w;
    for (int i = 0; i < kWeightCount; ++i) EXPECT_DOUBLE_EQ(it->weights[i], w[i]) << name << i;
  }
  EXPECT_EQ(builtin.size(), ebba::adaptation::Prioritization::presetNames().size());
  EXPECT_DOUBLE_EQ(spy.last().at(0).value<Weights>()[5], 0.0);  // w_ssm
  EXPECT_DOUBLE_EQ(spy.last().at(0).value<Weights>()[0], 0.8);  // w_velocity_x
}

TEST(OperatorKnowledge, RankingShowsBehaviorsAndMarksTheChosenCase) {
  KnowledgePanel panel;
  std::vector<CaseRankRow> rows(3);
  for (int i = 0; i < 3; ++i) {
    rows[i].case_id = 10 + i;
    rows[i].s_c = 0.9 - 0.1 * i;
    rows[i].counter = i + 1;
    rows[i].behavior.assign(ebba::control::kBehaviorSize, 0.0);
    rows[i].behavior[static_cast<int>(Param::t_cycle)] = 2.0 + i;
  }
  rows[1].chosen = true;
  panel.setCaseRanking(rows);
  QTableWidget* table = panel.rankingTable();
  ASSERT_EQ(table->columnCount(), 5 + ebba::control::kBehaviorSize);
  const int cycle_col = 5 + static_cast<int>(Param::t_cycle);
  EXPECT_EQ(table->horizontalHeaderItem(cycle_col)->text(), "t_cycle");
  EXPECT_EQ(table->item(2, cycle_col)->text(), "4");
  EXPECT_EQ(panel.chosenRow(), 1);
  EXPECT_TRUE(table->item(1, 0)->text().startsWith("★"));
  EXPECT_EQ(table->item(0, 0)->text(), "10");
  EXPECT_TRUE(table->item(1, 3)->font().bold());
  // Or by id, e.g. after exploration picked another one.
  rows[1].chosen = false;
  panel.setCaseRanking(rows);
  EXPECT_EQ(panel.chosenRow(), -1);
  panel.setChosenCase(12);
  EXPECT_EQ(panel.chosenRow(), 2);
  EXPECT_TRUE(table->item(2, 0)->text().startsWith("★"));
}

// --- sizes ------------------------------------------------------------------------------------

TEST(OperatorLayout, PanelsFitA1024x700Window) {
  // The station docks every panel in one column beside the 3D view: the run control on top,
  // below it the behavior panel (over the drive control), score board, knowledge,
  // prioritization and telemetry as tabs. At 1024 x 700 (less a 24 px status bar and a 22 px
  // menu bar, 22 px per dock title, 28 px for the tab bar) the column's minimum sizes must fit
  // beside a view of at least 480 px, or docks overlap.
  BehaviorPanel behavior;
  behavior.setSchema(schema());
  DriveControl drive;
  RunControl run;
  PrioritizationPanel prioritization;
  ScoreBoard score;
  KnowledgePanel knowledge;
  TelemetryPanel telemetry;
  telemetry.setSeries(TelemetryPanel::Group::Performance, performanceLike());
  auto min = [](QWidget& w) { return w.minimumSizeHint().expandedTo(w.minimumSize()); };
  const int width = 1024, height = 700 - 24 - 22, title = 22, tab_bar = 28, view_w = 480;
  const int column_w = std::max({min(behavior).width(), min(drive).width(), min(run).width(),
                                 min(prioritization).width(), min(score).width(),
                                 min(knowledge).width(), min(telemetry).width()});
  const int tabs_h =
      std::max({min(behavior).height() + min(drive).height(), min(prioritization).height(),
                min(score).height(), min(knowledge).height(), min(telemetry).height()});
  const int column_h = min(run).height() + title + tab_bar + title + tabs_h;
  const std::string sizes = "behavior " + std::to_string(min(behavior).height()) + ", drive " +
                            std::to_string(min(drive).height()) + ", run " +
                            std::to_string(min(run).height()) + ", tabs " + std::to_string(tabs_h);
  EXPECT_LE(column_w, width - view_w);
  EXPECT_LE(column_h, height) << sizes;
  // The knowledge panel's details fold away (that is part of why it fits) and come back.
  EXPECT_FALSE(knowledge.detailsVisible());
  auto* details = knowledge.findChild<QWidget*>("knowledgeDetails");
  ASSERT_NE(details, nullptr);
  EXPECT_TRUE(details->isHidden());
  knowledge.findChild<QToolButton*>("knowledgeDetailsToggle")->click();
  EXPECT_TRUE(knowledge.detailsVisible());
  EXPECT_FALSE(details->isHidden());
  knowledge.setDetailsVisible(false);
  // So do the drive control's limits; the toggle shows them meanwhile.
  EXPECT_FALSE(drive.limitsVisible());
  auto* limits = drive.findChild<QToolButton*>("driveLimitsToggle");
  ASSERT_NE(limits, nullptr);
  drive.setMaxima(0.25, 0.1, 12.0);
  EXPECT_TRUE(limits->text().contains("0.25")) << limits->text().toStdString();
  limits->click();
  EXPECT_TRUE(drive.limitsVisible());
  drive.setLimitsVisible(false);
  // Shown at those minimum sizes, nothing inside overlaps.
  for (QWidget* w : std::vector<QWidget*>{&drive, &run, &knowledge}) {
    w->resize(min(*w));
    w->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(w));
    std::vector<QRect> rects;
    for (QWidget* c : w->findChildren<QWidget*>(QString(), Qt::FindDirectChildrenOnly)) {
      if (c->isVisible() && !c->isWindow() && c->objectName() != "focusHighlight")
        rects.push_back(c->geometry());
    }
    for (size_t i = 0; i < rects.size(); ++i) {
      for (size_t j = i + 1; j < rects.size(); ++j) {
        EXPECT_FALSE(rects[i].intersects(rects[j])) << w->objectName().toStdString();
      }
    }
    w->hide();
  }
}
