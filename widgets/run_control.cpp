#include "widgets/run_control.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QToolButton>
#include <cmath>

#include "widgets/input_safety.h"

namespace ebba::widgets {

namespace {

void fillCombo(QComboBox* combo, const QStringList& items, const QString& current) {
  const QSignalBlocker block(combo);
  combo->clear();
  combo->addItems(items);
  const int i = combo->findText(current);
  if (i >= 0) combo->setCurrentIndex(i);
}

}  // namespace

RunControl::RunControl(QWidget* parent) : QWidget(parent) {
  qRegisterMetaType<Mode>("ebba::widgets::RunControl::Mode");
  setObjectName("runControl");
  auto* form = new QFormLayout(this);
  form->setContentsMargins(4, 4, 4, 4);
  form->setVerticalSpacing(3);
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);

  mode_ = new QComboBox;
  mode_->setObjectName("runMode");
  mode_->addItem(tr("Manual"), static_cast<int>(Mode::Manual));
  mode_->addItem(tr("Autonomous (case-based)"), static_cast<int>(Mode::AutonomousCaseBased));
  mode_->addItem(tr("Autonomous (model-based)"), static_cast<int>(Mode::AutonomousModelBased));
  mode_->setToolTip(
      tr("Manual: the operator sets the behavior. Autonomous: the behavior "
         "configurator chooses it from the knowledge base (cases or model)."));
  connect(mode_, QOverload<int>::of(&QComboBox::activated), this,
          [this](int) { emit modeChanged(mode()); });
  // Mode and learning, robot and track share a row each: the dock stays four rows short, and
  // the panels below it (tabs in the same column) keep the height.
  learning_ = new QCheckBox(tr("Learning"));
  learning_->setObjectName("runLearning");
  learning_->setToolTip(tr("Evaluate behaviors and add the experiences to the knowledge base"));
  connect(learning_, &QCheckBox::toggled, this, &RunControl::learningToggled);
  auto* modeRow = new QHBoxLayout;
  modeRow->addWidget(mode_, 1);
  modeRow->addWidget(learning_);
  form->addRow(tr("Mode"), modeRow);

  robot_ = new QComboBox;
  robot_->setObjectName("runRobot");
  robot_->setToolTip(tr("Robot model (restarts the simulation)"));
  connect(robot_, QOverload<int>::of(&QComboBox::activated), this,
          [this](int) { emit robotSelected(robot()); });
  track_ = new QComboBox;
  track_->setObjectName("runTrack");
  track_->setToolTip(tr("Track (terrain and path; restarts the simulation)"));
  connect(track_, QOverload<int>::of(&QComboBox::activated), this,
          [this](int) { emit trackSelected(track_->currentText()); });
  auto* scene = new QHBoxLayout;
  scene->addWidget(robot_, 1);
  scene->addSpacing(6);
  auto* trackLabel = new QLabel(tr("Track"));
  trackLabel->setBuddy(track_);
  scene->addWidget(trackLabel);
  scene->addSpacing(4);
  scene->addWidget(track_, 1);
  form->addRow(tr("Robot"), scene);

  auto* sim = new QHBoxLayout;
  sim->setSpacing(2);
  pause_ = new QToolButton;
  pause_->setObjectName("runPause");
  pause_->setCheckable(true);
  pause_->setText(tr("Pause"));
  pause_->setToolTip(tr("Pause / resume the simulation"));
  connect(pause_, &QToolButton::toggled, this, [this](bool paused) {
    pause_->setText(paused ? tr("Resume") : tr("Pause"));
    step_->setEnabled(paused);
    emit pauseToggled(paused);
  });
  step_ = new QToolButton;
  step_->setObjectName("runStep");
  step_->setText(tr("Step"));
  step_->setToolTip(tr("Advance 10 ms of simulated time while paused (.)"));
  step_->setEnabled(false);
  connect(step_, &QToolButton::clicked, this, &RunControl::stepRequested);
  speed_ = new QComboBox;
  speed_->setObjectName("runSpeed");
  speed_->setToolTip(tr("Simulated time per real time"));
  speed_->addItem(tr("real time"), 1.0);
  speed_->addItem(tr("× 2"), 2.0);
  speed_->addItem(tr("× 5"), 5.0);
  speed_->addItem(tr("× 10"), 10.0);
  speed_->addItem(tr("as fast as possible"), 0.0);
  connect(speed_, QOverload<int>::of(&QComboBox::activated), this,
          [this](int) { emit speedChanged(speed()); });
  sim->addWidget(pause_);
  sim->addWidget(step_);
  sim->addWidget(speed_, 1);
  form->addRow(tr("Simulation"), sim);

  auto* path = new QHBoxLayout;
  follow_ = new QCheckBox(tr("Follow path"));
  follow_->setObjectName("runFollowPath");
  follow_->setToolTip(tr("The trajectory follower commands the velocity along the track's path"));
  connect(follow_, &QCheckBox::toggled, this, &RunControl::followPathToggled);
  reset_ = new QPushButton(tr("Reset to path"));
  reset_->setObjectName("runResetToPath");
  reset_->setToolTip(tr("Put the robot back on the path (e.g. after a tip-over)"));
  connect(reset_, &QPushButton::clicked, this, &RunControl::resetToPathRequested);
  path->addWidget(follow_);
  path->addWidget(reset_);
  path->addStretch(1);
  form->addRow(tr("Path"), path);

  // Nothing here may change on a stray key or wheel turn: the combos change through their
  // popups only (their keys go on to the window, which drives with them), and a click never
  // leaves a button focused for the drive's Space to press it again.
  for (QComboBox* c : {mode_, robot_, track_, speed_}) guardComboKeys(c);
  tabFocusOnlyButtons(this);
}

void RunControl::setMode(Mode mode) {
  const QSignalBlocker block(mode_);
  mode_->setCurrentIndex(mode_->findData(static_cast<int>(mode)));
}

RunControl::Mode RunControl::mode() const {
  return static_cast<Mode>(mode_->currentData().toInt());
}

void RunControl::setLearning(bool on) {
  const QSignalBlocker block(learning_);
  learning_->setChecked(on);
}

void RunControl::setRobots(const QStringList& robots, const QString& current) {
  const QSignalBlocker block(robot_);
  robot_->clear();
  for (const QString& r : robots) robot_->addItem(r, r);
  if (current.isEmpty()) return;
  const int i = robot_->findData(current);
  if (i >= 0) {
    robot_->setCurrentIndex(i);
  } else {
    addRobotFolder(current);
  }
}

void RunControl::addRobotFolder(const QString& dir) {
  const QSignalBlocker block(robot_);
  int i = robot_->findData(dir);
  if (i < 0) {
    const QString name = QFileInfo(QDir::cleanPath(dir)).fileName();
    robot_->addItem(tr("%1 (folder)").arg(name.isEmpty() ? dir : name), dir);
    i = robot_->count() - 1;
    robot_->setItemData(i, QDir::toNativeSeparators(QFileInfo(dir).absoluteFilePath()),
                        Qt::ToolTipRole);
  }
  robot_->setCurrentIndex(i);
}

QString RunControl::robot() const {
  return robot_->currentData().toString();
}

void RunControl::setTracks(const QStringList& tracks, const QString& current) {
  fillCombo(track_, tracks, current);
}

void RunControl::setPaused(bool paused) {
  const QSignalBlocker block(pause_);
  pause_->setChecked(paused);
  pause_->setText(paused ? tr("Resume") : tr("Pause"));
  step_->setEnabled(paused);
}

bool RunControl::isPaused() const {
  return pause_->isChecked();
}

void RunControl::setSpeed(double factor) {
  int best = 0;
  double best_d = INFINITY;
  for (int i = 0; i < speed_->count(); ++i) {
    const double f = speed_->itemData(i).toDouble();
    const double d = (factor <= 0.0) == (f <= 0.0) ? std::abs(f - factor) : INFINITY;
    if (d < best_d) best_d = d, best = i;
  }
  const QSignalBlocker block(speed_);
  speed_->setCurrentIndex(best);
}

double RunControl::speed() const {
  return speed_->currentData().toDouble();
}

void RunControl::setFollowPath(bool on) {
  const QSignalBlocker block(follow_);
  follow_->setChecked(on);
}

}  // namespace ebba::widgets
