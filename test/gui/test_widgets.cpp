// The station's panels (widgets/) on their own: what they emit for what the operator does, and
// what they show for what they are given. main() is in test_station_window.cpp.
#include <gtest/gtest.h>

#include <qwt_plot_curve.h>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QMouseEvent>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QStyle>
#include <QStyleOptionSlider>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBrowser>
#include <QToolButton>
#include <QTreeWidget>

#include "core/yaml_reader.h"
#include "widgets/behavior_panel.h"
#include "widgets/drive_control.h"
#include "widgets/knowledge_panel.h"
#include "widgets/model_slice_plot.h"
#include "widgets/prioritization_panel.h"
#include "widgets/run_compare_plot.h"
#include "widgets/run_control.h"
#include "widgets/score_board.h"
#include "widgets/telemetry_panel.h"
#include "widgets/telemetry_plot.h"

using ebba::control::Behavior;
using ebba::control::BehaviorSchema;
using ebba::control::Param;
using namespace ebba::widgets;

namespace {

// The hexapod's limits (resources/robots/hexapod/robot.yaml).
BehaviorSchema testSchema() {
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

constexpr int kCycle = static_cast<int>(Param::t_cycle);

Behavior lastBehavior(const QSignalSpy& spy) {
  return spy.last().at(0).value<Behavior>();
}

QPoint handleCentre(QSlider* s) {
  QStyleOptionSlider opt;
  opt.initFrom(s);
  opt.orientation = s->orientation();
  opt.minimum = s->minimum();
  opt.maximum = s->maximum();
  opt.sliderPosition = s->sliderPosition();
  opt.sliderValue = s->value();
  opt.subControls = QStyle::SC_SliderGroove | QStyle::SC_SliderHandle;
  return s->style()->subControlRect(QStyle::CC_Slider, &opt, QStyle::SC_SliderHandle, s).center();
}

void moveWithButton(QWidget* w, const QPoint& pos) {
  QMouseEvent move(QEvent::MouseMove, pos, w->mapToGlobal(pos), Qt::NoButton, Qt::LeftButton,
                   Qt::NoModifier);
  QApplication::sendEvent(w, &move);
}

std::vector<FeatureSpec> specs(std::initializer_list<const char*> names) {
  std::vector<FeatureSpec> out;
  for (const char* n : names) out.push_back({n, "m", 0.0, 1.0});
  return out;
}

}  // namespace

TEST(Panels, BehaviorSliderDragEmitsOnlyOnRelease) {
  BehaviorPanel panel;
  panel.setSchema(testSchema());
  panel.resize(600, 760);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  QSignalSpy spy(&panel, &BehaviorPanel::behaviorEdited);
  QSlider* slider = panel.slider(kCycle);
  const int before = slider->value();
  const QPoint start = handleCentre(slider);
  QTest::mousePress(slider, Qt::LeftButton, Qt::NoModifier, start);
  ASSERT_TRUE(slider->isSliderDown());
  for (int dx = 10; dx <= 60; dx += 10) moveWithButton(slider, start + QPoint(dx, 0));
  EXPECT_GT(slider->value(), before);              // the slider moved ...
  EXPECT_EQ(spy.count(), 0);                       // ... but nothing was sent while dragging
  EXPECT_GT(panel.spinBox(kCycle)->value(), 2.0);  // the spin box follows the drag
  QTest::mouseRelease(slider, Qt::LeftButton, Qt::NoModifier, start + QPoint(60, 0));
  ASSERT_EQ(spy.count(), 1);
  const double sent = lastBehavior(spy)[Param::t_cycle];
  EXPECT_GT(sent, 2.0);
  EXPECT_NEAR(sent, panel.spinBox(kCycle)->value(), 1e-9);
  EXPECT_EQ(lastBehavior(spy)[Param::t_lift], 0.1);  // the rest unchanged
}

TEST(Panels, BehaviorEnterInSpinBoxEmits) {
  BehaviorPanel panel;
  panel.setSchema(testSchema());
  QSignalSpy spy(&panel, &BehaviorPanel::behaviorEdited);
  QDoubleSpinBox* spin = panel.spinBox(kCycle);
  spin->selectAll();
  QTest::keyClicks(spin, spin->locale().toString(2.5));  // "2,5" under LANG=de_DE
  EXPECT_EQ(spy.count(), 0);                             // typing alone does not send
  QTest::keyClick(spin, Qt::Key_Return);
  ASSERT_EQ(spy.count(), 1);
  EXPECT_DOUBLE_EQ(lastBehavior(spy)[Param::t_cycle], 2.5);
  EXPECT_DOUBLE_EQ(panel.behavior()[Param::t_cycle], 2.5);
  EXPECT_EQ(panel.slider(kCycle)->value(), 300);  // (2.5 - 1) / 5 of 1000
}

TEST(Panels, BehaviorResetToDefaultAndMinMax) {
  BehaviorPanel panel;
  const BehaviorSchema schema = testSchema();
  panel.setSchema(schema);
  Behavior b = schema.defaults();
  b[Param::t_cycle] = 4.0;
  b[Param::step_length_x] = 0.1;
  panel.setBehavior(b);
  QSignalSpy spy(&panel, &BehaviorPanel::behaviorEdited);
  auto* reset = panel.findChild<QToolButton*>("reset_t_cycle");
  ASSERT_NE(reset, nullptr);
  reset->click();
  ASSERT_EQ(spy.count(), 1);
  EXPECT_DOUBLE_EQ(lastBehavior(spy)[Param::t_cycle], 2.0);
  EXPECT_DOUBLE_EQ(lastBehavior(spy)[Param::step_length_x], 0.1);
  EXPECT_DOUBLE_EQ(panel.spinBox(kCycle)->value(), 2.0);

  // Per selection: the checked rows to their maximum, in one edit.
  panel.findChild<QCheckBox*>("select_t_lift")->setChecked(true);
  panel.findChild<QCheckBox*>("select_t_down")->setChecked(true);
  panel.findChild<QToolButton*>("selected_max")->click();
  ASSERT_EQ(spy.count(), 2);
  EXPECT_DOUBLE_EQ(lastBehavior(spy)[Param::t_lift], 0.3);
  EXPECT_DOUBLE_EQ(lastBehavior(spy)[Param::t_down], 0.3);
  panel.apply({static_cast<int>(Param::turn_rate)}, BehaviorPanel::Target::Min);
  EXPECT_DOUBLE_EQ(lastBehavior(spy)[Param::turn_rate], -0.35);
  // Resetting what is already at its default sends nothing.
  reset->click();
  EXPECT_EQ(spy.count(), 3);
}

TEST(Panels, BehaviorMarksParametersDifferingFromDefault) {
  BehaviorPanel panel;
  const BehaviorSchema schema = testSchema();
  panel.setSchema(schema);
  for (int i = 0; i < ebba::control::kBehaviorSize; ++i) EXPECT_FALSE(panel.isMarkedModified(i));
  Behavior b = schema.defaults();
  b[Param::body_shift_z] = 0.25;
  panel.setBehavior(b);
  EXPECT_TRUE(panel.isMarkedModified(static_cast<int>(Param::body_shift_z)));
  EXPECT_FALSE(panel.isMarkedModified(kCycle));
  auto* status = panel.findChild<QLabel*>("behaviorStatus");
  EXPECT_TRUE(status->text().contains("1 parameter")) << status->text().toStdString();
  panel.setBehavior(schema.defaults());
  EXPECT_FALSE(panel.isMarkedModified(static_cast<int>(Param::body_shift_z)));
}

TEST(Panels, BehaviorReadOnlyBlocksEditsAndShowsValues) {
  BehaviorPanel panel;
  const BehaviorSchema schema = testSchema();
  panel.setSchema(schema);
  panel.setReadOnly(true);
  QSignalSpy spy(&panel, &BehaviorPanel::behaviorEdited);
  Behavior b = schema.defaults();
  b[Param::t_cycle] = 3.0;
  b[Param::turn_rate] = -0.2;
  panel.setBehavior(b);
  EXPECT_DOUBLE_EQ(panel.spinBox(kCycle)->value(), 3.0);
  EXPECT_DOUBLE_EQ(panel.spinBox(static_cast<int>(Param::turn_rate))->value(), -0.2);
  EXPECT_EQ(panel.slider(kCycle)->value(), 400);
  EXPECT_FALSE(panel.slider(kCycle)->isEnabled());
  EXPECT_TRUE(panel.spinBox(kCycle)->isReadOnly());

  QDoubleSpinBox* spin = panel.spinBox(kCycle);
  spin->selectAll();
  QTest::keyClicks(spin, "5");
  QTest::keyClick(spin, Qt::Key_Return);
  panel.apply({kCycle}, BehaviorPanel::Target::Max);
  panel.findChild<QToolButton*>("reset_t_cycle")->click();
  EXPECT_EQ(spy.count(), 0);
  EXPECT_DOUBLE_EQ(panel.behavior()[Param::t_cycle], 3.0);
  EXPECT_DOUBLE_EQ(spin->value(), 3.0);

  panel.setReadOnly(false);
  panel.apply({kCycle}, BehaviorPanel::Target::Max);
  EXPECT_EQ(spy.count(), 1);
}

TEST(Panels, BehaviorPresetSaveLoadRoundTrip) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString file = dir.filePath("preset.yaml");
  BehaviorPanel panel;
  const BehaviorSchema schema = testSchema();
  panel.setSchema(schema);
  Behavior b = schema.defaults();
  b[Param::t_cycle] = 3.25;
  b[Param::step_length_x] = -0.125;
  b[Param::body_rot_pitch] = 0.3;
  panel.setBehavior(b);
  QString message;
  ASSERT_TRUE(panel.savePreset(file, &message)) << message.toStdString();

  panel.apply({0, 1, 2, kCycle, static_cast<int>(Param::step_length_x)},
              BehaviorPanel::Target::Default);
  ASSERT_NE(panel.behavior(), b);
  QSignalSpy spy(&panel, &BehaviorPanel::behaviorEdited);
  ASSERT_TRUE(panel.loadPreset(file, &message)) << message.toStdString();
  EXPECT_TRUE(message.isEmpty());
  ASSERT_EQ(spy.count(), 1);
  EXPECT_EQ(lastBehavior(spy), b);
  EXPECT_EQ(panel.behavior(), b);
  EXPECT_DOUBLE_EQ(panel.spinBox(kCycle)->value(), 3.25);

  // A broken preset is an error message, not a crash, and changes nothing.
  const QString bad = dir.filePath("bad.yaml");
  QFile f(bad);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write("t_cycle: 2.0\nno_such_parameter: 1.0\n");
  f.close();
  EXPECT_FALSE(panel.loadPreset(bad, &message));
  EXPECT_TRUE(message.contains("no_such_parameter")) << message.toStdString();
  EXPECT_FALSE(panel.loadPreset(dir.filePath("missing.yaml"), &message));
  EXPECT_EQ(panel.behavior(), b);
  EXPECT_EQ(spy.count(), 1);
}

TEST(Panels, PrioritizationPresetEmitsTable52) {
  PrioritizationPanel panel;
  QSignalSpy spy(&panel, &PrioritizationPanel::prioritizationChanged);
  ASSERT_TRUE(panel.selectPreset("efficiency"));
  ASSERT_EQ(spy.count(), 1);
  EXPECT_DOUBLE_EQ(spy.last().at(0).value<Weights>()[8], 1.0);  // w_epd

  QComboBox* combo = panel.presetCombo();
  const int index = combo->findText("path_following");
  ASSERT_GT(index, 0);
  combo->setCurrentIndex(index);
  emit combo->activated(index);  // as a click on the entry does
  ASSERT_EQ(spy.count(), 2);
  const Weights expected = {0.8, 0.2, 1.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.1, 0.1};
  const Weights got = spy.last().at(0).value<Weights>();
  for (int i = 0; i < kWeightCount; ++i) EXPECT_DOUBLE_EQ(got[i], expected[i]) << i;
  EXPECT_DOUBLE_EQ(panel.spinBox(0)->value(), 0.8);
  EXPECT_EQ(panel.slider(2)->value(), 100);

  // A live edit emits and turns the combo to "custom".
  QDoubleSpinBox* ssm = panel.spinBox(5);
  ssm->selectAll();
  QTest::keyClicks(ssm, ssm->locale().toString(0.5));
  QTest::keyClick(ssm, Qt::Key_Return);
  ASSERT_EQ(spy.count(), 3);
  EXPECT_DOUBLE_EQ(spy.last().at(0).value<Weights>()[5], 0.5);
  EXPECT_EQ(panel.currentPreset(), "custom");
  // Display only: no signal.
  panel.setWeights(expected);
  EXPECT_EQ(spy.count(), 3);
  EXPECT_EQ(panel.currentPreset(), "path_following");
}

TEST(Panels, TelemetryRingBufferAndCsvExport) {
  TelemetryPlot plot;
  plot.setSeries({{"a", "m", 0, 1}, {"b", "", 0, 1}, {"c", "W", 0, 100}}, 100);
  plot.setTimeWindow(1000.0);
  const int redraws = plot.redrawCount();
  for (int i = 0; i < 250; ++i) plot.addSample(0.01 * i, {1.0 * i, 2.0 * i, 3.0 * i});
  EXPECT_EQ(plot.redrawCount(), redraws);  // adding does not draw
  ASSERT_EQ(plot.buffer().size(), 100u);
  EXPECT_EQ(plot.buffer().capacity(), 100u);
  EXPECT_NEAR(plot.buffer().time(0), 1.5, 1e-12);  // the 150 oldest are gone
  EXPECT_DOUBLE_EQ(plot.buffer().value(99, 2), 3.0 * 249);

  plot.setSeriesVisible(1, false);
  QTemporaryDir dir;
  const QString file = dir.filePath("telemetry.csv");
  QString error;
  ASSERT_TRUE(plot.exportCsv(file, &error)) << error.toStdString();
  QFile f(file);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly | QIODevice::Text));
  const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
  ASSERT_EQ(lines.size(), 101);
  EXPECT_EQ(lines[0], "t [s],a [m],c [W]");
  EXPECT_EQ(lines[1], "1.5,150,450");
  EXPECT_EQ(lines.last(), "2.49,249,747");

  // Shown, the timer redraws; paused, the view stays frozen while data keeps coming.
  plot.resize(500, 300);
  plot.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&plot));
  QTRY_VERIFY_WITH_TIMEOUT(plot.redrawCount() > redraws, 1000);
  plot.setPaused(true);
  QTest::qWait(60);
  const int frozen = plot.redrawCount();
  for (int i = 250; i < 260; ++i) plot.addSample(0.01 * i, {1.0 * i, 2.0 * i, 3.0 * i});
  QTest::qWait(120);
  EXPECT_EQ(plot.redrawCount(), frozen);
  EXPECT_NEAR(plot.buffer().time(99), 2.59, 1e-12);
  EXPECT_TRUE(plot.exportPng(dir.filePath("plot.png"), &error)) << error.toStdString();
  EXPECT_GT(QFile(dir.filePath("plot.png")).size(), 0);
}

TEST(Panels, TelemetryPanelHasThreeGroups) {
  TelemetryPanel panel;
  panel.setSeries(TelemetryPanel::Group::Context, specs({"slope_x", "slope_y"}), 10);
  panel.addSample(TelemetryPanel::Group::Context, 0.0, {1.0, 2.0});
  EXPECT_EQ(panel.plot(TelemetryPanel::Group::Context)->buffer().size(), 1u);
  EXPECT_EQ(panel.plot(TelemetryPanel::Group::Performance)->buffer().size(), 0u);
  EXPECT_NE(panel.plot(TelemetryPanel::Group::Behavior), nullptr);
}

TEST(Panels, ScoreBoardShowsValues) {
  ScoreBoard board;
  ScoreValues s;
  s.accuracy = 0.834;
  s.efficiency = 0.5;
  s.stability = 0.25;
  s.completed = 1.0;
  s.overall = 0.646;
  s.failures = 2;
  board.setScores(s);
  board.setOperatorName("Alice");
  EXPECT_EQ(board.bar(ScoreBoard::Score::Accuracy)->format(), "83.4 %");
  EXPECT_EQ(board.bar(ScoreBoard::Score::Accuracy)->value(), 834);
  EXPECT_EQ(board.bar(ScoreBoard::Score::Completed)->format(), "100.0 %");
  EXPECT_EQ(board.failuresLabel()->text(), "2");
  EXPECT_TRUE(board.findChild<QLabel*>("scoreOperator")->text().contains("Alice"));

  std::vector<RunRecord> runs(3);
  runs[0] = {"2024-05-01", "Alice", "manual", "outdoor", s, 300, {}};
  runs[1] = {"2024-05-02", "Bob", "case-based", "outdoor", s, 280, {}};
  runs[2] = {"2024-05-03", "Carol", "manual", "indoor", s, 200, {}};
  runs[1].scores.overall = 0.9;
  board.setPastRuns(runs);
  EXPECT_EQ(board.pastRunsTable()->rowCount(), 3);

  EXPECT_FALSE(board.isShowingReport());
  board.showFinalReport({"2024-05-04", "Dave", "manual", "outdoor", s, 250, {}});
  EXPECT_TRUE(board.isShowingReport());
  const QString report = board.reportView()->toPlainText();
  EXPECT_TRUE(report.contains("Dave"));
  EXPECT_TRUE(report.contains("83.4 %"));
  EXPECT_TRUE(report.contains("Rank 2 of 3")) << report.toStdString();
  QSignalSpy closed(&board, &ScoreBoard::reportClosed);
  board.findChild<QPushButton*>("scoreCloseReport")->click();
  EXPECT_EQ(closed.count(), 1);
  EXPECT_FALSE(board.isShowingReport());
}

namespace {

// A run whose overall score climbs from `from` to `to` over 10 m in 1 m steps, one failure at
// 6 m; the time per metre is `s_per_m`.
RunRecord tracedRun(const QString& who, double from, double to, double s_per_m) {
  RunRecord r;
  r.date = "2026-12-20T10:00:00Z";
  r.operator_name = who;
  r.mode = "manual";
  r.track = "drc";
  for (int i = 0; i <= 10; ++i) {
    RunTraceSample p;
    p.s_m = i;
    p.t_s = i * s_per_m;
    p.overall = from + (to - from) * i / 10.0;
    p.accuracy = 0.9;
    p.efficiency = 0.4;
    p.stability = 0.7;
    p.failures = i >= 6 ? 1 : 0;
    r.trace.push_back(p);
  }
  r.scores.overall = to;
  return r;
}

}  // namespace

TEST(Panels, ScoreBoardComparesTwoSelectedRunsAlongThePath) {
  ScoreBoard board;
  std::vector<RunRecord> runs = {tracedRun("ann", 0.2, 0.6, 10.0), tracedRun("ben", 0.3, 0.8, 8.0),
                                 tracedRun("old", 0.5, 0.5, 9.0)};
  runs[2].trace.clear();  // stored by an older EBBA: nothing to compare
  board.setPastRuns(runs);
  QTableWidget* table = board.pastRunsTable();
  QPushButton* compare = board.compareButton();
  ASSERT_NE(compare, nullptr);
  EXPECT_FALSE(compare->isEnabled());  // nothing selected
  table->selectRow(0);
  EXPECT_FALSE(compare->isEnabled());                          // one run
  table->setSelectionMode(QAbstractItemView::MultiSelection);  // as Ctrl+click does
  table->selectRow(2);
  EXPECT_FALSE(compare->isEnabled());  // the second has no trace
  table->clearSelection();
  table->selectRow(0);
  table->selectRow(1);
  ASSERT_TRUE(compare->isEnabled());
  EXPECT_EQ(board.selectedRuns(), (std::vector<int>{0, 1}));
  // Sorting the table (by overall, descending) keeps the runs the rows stand for.
  table->sortItems(9, Qt::DescendingOrder);
  EXPECT_EQ(table->item(0, 1)->text(), "ben");
  std::vector<int> selected = board.selectedRuns();
  std::sort(selected.begin(), selected.end());
  EXPECT_EQ(selected, (std::vector<int>{0, 1}));

  QSignalSpy asked(&board, &ScoreBoard::compareRequested);
  compare->click();
  ASSERT_EQ(asked.count(), 1);
  const int a = asked[0][0].toInt(), b = asked[0][1].toInt();
  EXPECT_EQ(std::min(a, b), 0);
  EXPECT_EQ(std::max(a, b), 1);
  board.showComparison(0, 1, {"overall line", "accuracy line", "efficiency line", "stab line"});
  ASSERT_TRUE(board.isShowingComparison());
  RunComparePlot* plot = board.comparePlot();
  // Both curves in percent along the path, the failure of each marked at 6 m.
  ASSERT_EQ(plot->curve(0)->dataSize(), 11u);
  EXPECT_DOUBLE_EQ(plot->curve(0)->sample(10).y(), 60.0);
  EXPECT_DOUBLE_EQ(plot->curve(1)->sample(10).y(), 80.0);
  EXPECT_DOUBLE_EQ(plot->curve(1)->sample(10).x(), 10.0);
  ASSERT_EQ(plot->failureMarks(1)->dataSize(), 1u);
  EXPECT_DOUBLE_EQ(plot->failureMarks(1)->sample(0).x(), 6.0);
  EXPECT_TRUE(plot->curve(1)->title().text().contains("ben"));
  EXPECT_EQ(plot->leadText(), "overall line");
  // Over time: B's curve ends at 80 s, A's at 100 s.
  plot->setAxis(RunComparePlot::Axis::Time);
  EXPECT_DOUBLE_EQ(plot->curve(1)->sample(10).x(), 80.0);
  EXPECT_DOUBLE_EQ(plot->curve(0)->sample(10).x(), 100.0);
  const QString readout = plot->readoutAt(48.0);  // B's nearest point 48 s (6 m), A's 50 s (5 m)
  EXPECT_TRUE(readout.contains("A: 40.0 %")) << readout.toStdString();
  EXPECT_TRUE(readout.contains("B: 60.0 %")) << readout.toStdString();
  EXPECT_TRUE(readout.contains("1 failures")) << readout.toStdString();
  // Another score: the y values and the line follow.
  board.findChild<QComboBox*>("runCompareScore")->setCurrentIndex(2);
  EXPECT_EQ(plot->score(), RunComparePlot::Score::Efficiency);
  EXPECT_DOUBLE_EQ(plot->curve(0)->sample(3).y(), 40.0);
  EXPECT_EQ(plot->leadText(), "efficiency line");
  QTemporaryDir dir;
  const QString png = dir.filePath("cmp.png");
  ASSERT_TRUE(plot->exportPng(png));
  QImage image(png);
  EXPECT_EQ(image.width(), 900);
  EXPECT_FALSE(plot->exportPng("/nonexistent/dir/cmp.png"));
  board.findChild<QPushButton*>("runCompareClose")->click();
  EXPECT_FALSE(board.isShowingComparison());
}

TEST(Panels, KnowledgePanelRankingRowsAndSignals) {
  KnowledgePanel panel;
  panel.setTopN(3);
  std::vector<CaseRankRow> rows;
  for (int i = 0; i < 5; ++i) {
    CaseRankRow row;
    row.case_id = 100 + i;
    row.s_c = 0.95 - 0.1 * i;
    row.s_a = 0.9;
    row.s_z = 0.8;
    row.counter = i + 1;
    rows.push_back(row);
  }
  panel.setCaseRanking(rows);
  QTableWidget* table = panel.rankingTable();
  ASSERT_EQ(table->rowCount(), 3);
  EXPECT_EQ(table->item(0, 0)->text(), "100");
  EXPECT_EQ(table->item(0, 1)->text(), "0.950");
  EXPECT_EQ(table->item(2, 4)->text(), "3");
  panel.setTopN(10);
  EXPECT_EQ(table->rowCount(), 5);

  panel.setFeatures(specs({"slope_x", "slope_y", "obstacle_height", "roughness"}), {});
  ExperienceView e;
  e.b.assign(19, 0.5);
  e.z = {1, 2, 3, 4};
  e.p = {0.1, 0.2};
  panel.setLastExperience(e);
  EXPECT_EQ(panel.experienceTree()->topLevelItemCount(), 3);
  EXPECT_EQ(panel.experienceTree()->topLevelItem(0)->childCount(), 19);
  EXPECT_EQ(panel.experienceTree()->topLevelItem(1)->child(2)->text(0), "obstacle_height");

  QSignalSpy rec(&panel, &KnowledgePanel::recordingToggled);
  panel.setRecording(true);  // display only
  EXPECT_EQ(rec.count(), 0);
  panel.recordButton()->click();
  ASSERT_EQ(rec.count(), 1);
  EXPECT_FALSE(rec.last().at(0).toBool());

  QSignalSpy name(&panel, &KnowledgePanel::operatorNameChanged);
  QTest::keyClicks(panel.operatorEdit(), "Alice");
  QTest::keyClick(panel.operatorEdit(), Qt::Key_Return);
  ASSERT_EQ(name.count(), 1);
  EXPECT_EQ(name.last().at(0).toString(), "Alice");

  panel.modelSlice()->setSlice("t_cycle [s]", "velocity_x [m/s]", {1, 2, 3}, {0.1, 0.2, 0.15},
                               {0.01, 0.02, 0.05});
  EXPECT_EQ(panel.modelSlice()->sliceSize(), 3);
}

TEST(Panels, DriveControlKeyPressCommandsReleaseZeroes) {
  QWidget view;  // stands in for the 3D view
  DriveControl drive;
  drive.setMaxima(0.2, 0.1, 12.0);
  drive.attachTo(&view);
  QSignalSpy spy(&drive, &DriveControl::velocityCommand);
  QTest::keyPress(&view, Qt::Key_W);
  ASSERT_EQ(spy.count(), 1);
  EXPECT_DOUBLE_EQ(spy.last().at(0).toDouble(), 0.2);
  EXPECT_DOUBLE_EQ(spy.last().at(1).toDouble(), 0.0);
  QTest::keyPress(&view, Qt::Key_Left);  // and turn left
  ASSERT_EQ(spy.count(), 2);
  EXPECT_DOUBLE_EQ(spy.last().at(2).toDouble(), 12.0);
  QTest::keyRelease(&view, Qt::Key_Left);
  QTest::keyRelease(&view, Qt::Key_W);
  ASSERT_EQ(spy.count(), 4);
  EXPECT_DOUBLE_EQ(spy.last().at(0).toDouble(), 0.0);
  EXPECT_DOUBLE_EQ(spy.last().at(2).toDouble(), 0.0);
  // Other keys pass through; the stop button sends zero.
  QTest::keyPress(&view, Qt::Key_X);
  EXPECT_EQ(spy.count(), 4);
  QSignalSpy stopped(&drive, &DriveControl::stopRequested);
  QTest::keyPress(&view, Qt::Key_D);
  EXPECT_DOUBLE_EQ(spy.last().at(1).toDouble(), -0.1);
  drive.findChild<QPushButton*>("driveStop")->click();
  EXPECT_EQ(stopped.count(), 1);
  EXPECT_DOUBLE_EQ(spy.last().at(1).toDouble(), 0.0);
}

TEST(Panels, DriveControlShowsTheFollowersCommandWithoutSendingIt) {
  DriveControl drive;
  QSignalSpy spy(&drive, &DriveControl::velocityCommand);
  const QString zero = "vx 0.00 m/s, vy 0.00 m/s, vrot 0.0 deg/s";
  EXPECT_EQ(drive.commandText(), zero);
  drive.showExternalCommand("follower", 0.1, 0.0, -4.5);
  EXPECT_TRUE(drive.showsExternalCommand());
  EXPECT_EQ(drive.commandText(), "follower: vx 0.10 m/s, vy 0.00 m/s, vrot -4.5 deg/s");
  EXPECT_EQ(spy.count(), 0);  // shown, not sent
  drive.clearExternalCommand();
  EXPECT_FALSE(drive.showsExternalCommand());
  EXPECT_EQ(drive.commandText(), zero);
}

TEST(Panels, RunControlEmitsModeAndSpeedChanges) {
  RunControl run;
  run.setRobots({"hexapod", "quadruped"}, "quadruped");
  EXPECT_EQ(run.robotCombo()->currentText(), "quadruped");
  QSignalSpy mode(&run, &RunControl::modeChanged);
  run.setMode(RunControl::Mode::AutonomousCaseBased);  // display only
  EXPECT_EQ(mode.count(), 0);
  EXPECT_EQ(run.mode(), RunControl::Mode::AutonomousCaseBased);
  QComboBox* combo = run.modeCombo();
  combo->setCurrentIndex(2);
  emit combo->activated(2);
  ASSERT_EQ(mode.count(), 1);
  EXPECT_EQ(mode.last().at(0).value<RunControl::Mode>(), RunControl::Mode::AutonomousModelBased);

  QSignalSpy speed(&run, &RunControl::speedChanged);
  QComboBox* s = run.speedCombo();
  s->setCurrentIndex(s->count() - 1);
  emit s->activated(s->count() - 1);
  ASSERT_EQ(speed.count(), 1);
  EXPECT_DOUBLE_EQ(speed.last().at(0).toDouble(), 0.0);  // as fast as possible
  run.setSpeed(5.0);
  EXPECT_DOUBLE_EQ(run.speed(), 5.0);

  QSignalSpy pause(&run, &RunControl::pauseToggled);
  QSignalSpy step(&run, &RunControl::stepRequested);
  auto* step_button = run.findChild<QToolButton*>("runStep");
  EXPECT_FALSE(step_button->isEnabled());
  run.findChild<QToolButton*>("runPause")->click();
  ASSERT_EQ(pause.count(), 1);
  EXPECT_TRUE(pause.last().at(0).toBool());
  step_button->click();
  EXPECT_EQ(step.count(), 1);
}

TEST(Panels, PanelsFitTheStationAt1280x800) {
  // Docked side by side around the 3D view: each panel must fit a third of the width and
  // the height without squeezing its text.
  BehaviorPanel behavior;
  behavior.setSchema(testSchema());
  PrioritizationPanel prioritization;
  ScoreBoard score;
  KnowledgePanel knowledge;
  RunControl run;
  DriveControl drive;
  TelemetryPanel telemetry;
  const std::vector<QWidget*> panels = {&behavior, &prioritization, &score,    &knowledge,
                                        &run,      &drive,          &telemetry};
  for (QWidget* w : panels) {
    const QSize min = w->minimumSizeHint();
    EXPECT_LE(min.width(), 1280 / 2) << w->objectName().toStdString();
    EXPECT_LE(min.height(), 760) << w->objectName().toStdString();
    EXPECT_FALSE(w->objectName().isEmpty());
  }
  behavior.resize(behavior.sizeHint().width(), 760);
  behavior.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&behavior));
  // Every row's name is readable: its label is not narrower than its text.
  for (auto* box : behavior.findChildren<QCheckBox*>()) {
    EXPECT_GE(box->width(), box->fontMetrics().horizontalAdvance(box->text()))
        << box->text().toStdString();
  }
}
