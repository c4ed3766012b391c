#include "widgets/behavior_panel.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QScrollArea>
#include <QScrollBar>
#include <QSlider>
#include <QTextStream>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <exception>

#include "widgets/input_safety.h"

namespace ebba::widgets {

using control::Param;
using control::paramInfo;

namespace {

constexpr int kSliderSteps = 1000;
const char* kModifiedColour = "#b35900";

QString paramTooltip(int i, const control::ParamLimits& l) {
  const auto& p = paramInfo()[i];
  const QString unit = *p.unit ? QString(" %1").arg(p.unit) : QString();
  return QStringLiteral("<b>%1</b><br>%2<br>limits [%3, %4]%5, default %6%5")
      .arg(p.name, p.description)
      .arg(l.min)
      .arg(l.max)
      .arg(unit)
      .arg(l.def);
}

}  // namespace

BehaviorPanel::BehaviorPanel(QWidget* parent) : QWidget(parent) {
  qRegisterMetaType<control::Behavior>();
  setObjectName("behaviorPanel");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 4, 2, 4);
  layout->setSpacing(4);
  layout->addWidget(buildToolbar());

  banner_ = new QLabel(tr("Autonomous mode: showing the behavior configurator's live choice."));
  banner_->setObjectName("behaviorReadOnlyBanner");
  banner_->setWordWrap(true);
  banner_->setStyleSheet(
      "QLabel { background: #fff4d6; border: 1px solid #e0c36b; padding: 3px; }");
  banner_->hide();
  layout->addWidget(banner_);

  auto* body = new QWidget;
  auto* groups = new QVBoxLayout(body);
  groups->setContentsMargins(0, 0, 0, 0);
  groups->setSpacing(4);
  groups->addWidget(
      buildGroup(tr("Timing"), {Param::t_cycle, Param::t_lift, Param::t_down, Param::t_shift,
                                Param::phase_shift, Param::phase_shortage}));
  groups->addWidget(
      buildGroup(tr("Steps"), {Param::step_length_x, Param::step_length_y, Param::step_length_z,
                               Param::step_base_x, Param::step_base_y, Param::turn_rate}));
  groups->addWidget(buildGroup(tr("Posture"), {Param::body_rot_roll, Param::body_rot_pitch,
                                               Param::body_rot_yaw, Param::body_shift_z}));
  groups->addWidget(
      buildGroup(tr("Body"), {Param::body_shift_x, Param::body_shift_y, Param::com_cpg_scale}));
  groups->addStretch(1);

  auto* scroll = new QScrollArea;
  scroll->setObjectName("behaviorScroll");
  scroll->setWidget(body);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  // No horizontal scrolling: the rows (with their buttons) always fit. Narrow, the rows drop
  // their min / max labels (the limits stay in the tooltips), so the panel fits a side dock of
  // a 1024 px window.
  const int bar = scroll->verticalScrollBar()->sizeHint().width() + 4;
  for (Row& r : rows_) {
    r.min->setVisible(false);
    r.max->setVisible(false);
  }
  int narrow = 0;
  for (QGroupBox* group : body->findChildren<QGroupBox*>()) {
    group->layout()->invalidate();
    group->updateGeometry();  // drops the body layout's cached size of the group
    narrow = std::max(narrow, group->minimumSizeHint().width());
  }
  body->layout()->invalidate();
  narrow += bar;
  // Each row's min and max label with the grid spacing before it.
  wide_width_ = narrow + 2 * (rows_[0].min->minimumWidth() + 4);
  scroll->setMinimumWidth(narrow);
  scroll_ = scroll;
  scroll->installEventFilter(this);
  layout->addWidget(scroll, 1);

  status_ = new QLabel;
  status_->setObjectName("behaviorStatus");
  layout->addWidget(status_);
  setEnabled(false);
  status_->setText(tr("No robot loaded."));
  // Scrolling the panel with the wheel never edits (and sends) a parameter.
  guardWheel(this);
}

QWidget* BehaviorPanel::buildToolbar() {
  // Two rows (presets and reset-all; the selection's targets), so that the panel fits a narrow
  // side dock.
  auto* bar = new QWidget;
  auto* rows = new QVBoxLayout(bar);
  rows->setContentsMargins(0, 0, 0, 0);
  rows->setSpacing(0);
  auto* h = new QHBoxLayout;
  h->setSpacing(2);
  rows->addLayout(h);
  auto button = [&](const QString& text, const QString& tip, const char* name) {
    auto* b = new QToolButton;
    b->setText(text);
    b->setToolTip(tip);
    b->setObjectName(name);
    b->setAutoRaise(true);
    h->addWidget(b);
    return b;
  };
  load_ = button(tr("Load…"), tr("Load a behavior preset (YAML name: value)"), "presetLoad");
  connect(load_, &QToolButton::clicked, this, &BehaviorPanel::onLoadPreset);
  auto* save = button(tr("Save…"), tr("Save the shown behavior as a preset (YAML)"), "presetSave");
  connect(save, &QToolButton::clicked, this, &BehaviorPanel::onSavePreset);
  h->addStretch(1);
  auto* all = button(tr("All defaults"), tr("Reset every parameter to its default"), "allDefault");
  connect(all, &QToolButton::clicked, this, [this] {
    std::vector<int> every(control::kBehaviorSize);
    for (int i = 0; i < control::kBehaviorSize; ++i) every[i] = i;
    apply(every, Target::Default);
  });
  edit_buttons_.push_back(all);

  h = new QHBoxLayout;
  h->setSpacing(2);
  rows->addLayout(h);
  h->addWidget(new QLabel(tr("Selected:")));
  const std::array<std::pair<Target, const char*>, 3> targets = {
      {{Target::Default, "default"}, {Target::Min, "min"}, {Target::Max, "max"}}};
  for (const auto& [target, text] : targets) {
    auto* b = button(tr(text), tr("Set the checked parameters to their %1").arg(tr(text)),
                     (std::string("selected_") + text).c_str());
    connect(b, &QToolButton::clicked, this, [this, t = target] { apply(selectedParams(), t); });
    edit_buttons_.push_back(b);
  }
  h->addStretch(1);
  return bar;
}

QWidget* BehaviorPanel::buildGroup(const QString& title, const std::vector<Param>& params) {
  auto* box = new QGroupBox(title);
  box->setObjectName("group_" + title.toLower());
  auto* grid = new QGridLayout(box);
  grid->setContentsMargins(4, 4, 4, 4);
  grid->setHorizontalSpacing(4);
  grid->setVerticalSpacing(2);
  grid->setColumnStretch(2, 1);
  int line = 0;
  for (Param p : params) buildRow(grid, line++, static_cast<int>(p));
  return box;
}

void BehaviorPanel::buildRow(QGridLayout* grid, int line, int i) {
  const auto& info = paramInfo()[i];
  Row& r = rows_[i];
  const QString name = info.name;
  r.name = new QCheckBox(name);
  r.name->setObjectName("select_" + name);
  r.name->setContextMenuPolicy(Qt::CustomContextMenu);
  r.name->setMinimumWidth(r.name->fontMetrics().horizontalAdvance("phase_shortage") + 28);
  connect(r.name, &QCheckBox::customContextMenuRequested, this,
          [this, i](const QPoint& pos) { showRowMenu(i, rows_[i].name->mapToGlobal(pos)); });

  QFont small = font();
  small.setPointSizeF(small.pointSizeF() * 0.85);
  r.min = new QLabel;
  r.max = new QLabel;
  for (QLabel* l : {r.min, r.max}) {
    l->setFont(small);
    l->setStyleSheet("color: #777;");
    l->setMinimumWidth(l->fontMetrics().horizontalAdvance("-0.000"));
  }
  r.min->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
  r.min->setToolTip(tr("minimum"));
  r.max->setToolTip(tr("maximum"));

  r.slider = new QSlider(Qt::Horizontal);
  r.slider->setObjectName("slider_" + name);
  r.slider->setRange(0, kSliderSteps);
  r.slider->setPageStep(kSliderSteps / 10);
  r.slider->setMinimumWidth(32);
  connect(r.slider, &QSlider::valueChanged, this, [this, i](int pos) {
    Row& row = rows_[i];
    const double v = fromSlider(i, pos);
    if (row.slider->isSliderDown()) {
      // Dragging: show the value, send it on release.
      const QSignalBlocker block(row.spin);
      row.spin->setValue(v);
    } else {
      commit(i, v);
    }
  });
  connect(r.slider, &QSlider::sliderReleased, this,
          [this, i] { commit(i, fromSlider(i, rows_[i].slider->value())); });

  r.spin = new QDoubleSpinBox;
  r.spin->setObjectName("spin_" + name);
  r.spin->setKeyboardTracking(false);
  r.spin->setAccelerated(true);
  r.spin->setMinimumWidth(r.spin->fontMetrics().horizontalAdvance("-0.0000") + 30);
  connect(r.spin, &QDoubleSpinBox::editingFinished, this,
          [this, i] { commit(i, rows_[i].spin->value()); });

  r.unit = new QLabel(*info.unit ? info.unit : "–");
  r.unit->setMinimumWidth(r.unit->fontMetrics().horizontalAdvance("rad") + 4);
  r.unit->setToolTip(*info.unit ? tr("unit: %1").arg(info.unit) : tr("dimensionless"));

  r.reset = new QToolButton;
  r.reset->setObjectName("reset_" + name);
  r.reset->setText("↺");
  r.reset->setAutoRaise(true);
  r.reset->setToolTip(tr("Reset %1 to its default (right-click the name for min / max)").arg(name));
  connect(r.reset, &QToolButton::clicked, this, [this, i] { apply({i}, Target::Default); });
  edit_buttons_.push_back(r.reset);

  grid->addWidget(r.name, line, 0);
  grid->addWidget(r.min, line, 1);
  grid->addWidget(r.slider, line, 2);
  grid->addWidget(r.max, line, 3);
  grid->addWidget(r.spin, line, 4);
  grid->addWidget(r.unit, line, 5);
  grid->addWidget(r.reset, line, 6);
}

bool BehaviorPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == scroll_ && event->type() == QEvent::Resize) {
    const bool wide = scroll_->width() >= wide_width_;
    for (Row& r : rows_) {
      r.min->setVisible(wide);
      r.max->setVisible(wide);
    }
  }
  return QWidget::eventFilter(watched, event);
}

void BehaviorPanel::showRowMenu(int i, const QPoint& global_pos) {
  if (read_only_ || !have_schema_) return;
  QMenu menu(this);
  const auto& l = schema_.limits(i);
  menu.addAction(tr("Default (%1)").arg(l.def), this, [this, i] { apply({i}, Target::Default); });
  menu.addAction(tr("Minimum (%1)").arg(l.min), this, [this, i] { apply({i}, Target::Min); });
  menu.addAction(tr("Maximum (%1)").arg(l.max), this, [this, i] { apply({i}, Target::Max); });
  menu.exec(global_pos);
}

void BehaviorPanel::setSchema(const control::BehaviorSchema& schema) {
  schema_ = schema;
  have_schema_ = true;
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    Row& r = rows_[i];
    const auto& l = schema_.limits(i);
    const double span = l.max - l.min;
    r.decimals = span < 2.0 ? 3 : 2;
    const QSignalBlocker block(r.spin);
    r.spin->setDecimals(r.decimals);
    r.spin->setRange(l.min, l.max);
    r.spin->setSingleStep(span > 0 ? rounded(i, span / 100.0) : 0.0);
    if (r.spin->singleStep() <= 0.0) r.spin->setSingleStep(std::pow(10.0, -r.decimals));
    r.min->setText(QString::number(l.min, 'g', 4));
    r.max->setText(QString::number(l.max, 'g', 4));
    const QString tip = paramTooltip(i, l);
    r.name->setToolTip(tip);
    r.slider->setToolTip(tip);
    r.spin->setToolTip(tip);
  }
  setEnabled(true);
  setBehavior(schema_.defaults());
}

void BehaviorPanel::setBehavior(const control::Behavior& b) {
  if (!have_schema_) return;
  const control::Behavior clamped = schema_.clamp(b);
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    const Row& r = rows_[i];
    const bool user_editing = !read_only_ && (r.slider->isSliderDown() || r.spin->hasFocus());
    if (user_editing) continue;
    behavior_[i] = clamped[i];
    showRow(i);
  }
  updateMarks();
}

void BehaviorPanel::showRow(int i) {
  Row& r = rows_[i];
  const QSignalBlocker b1(r.slider);
  const QSignalBlocker b2(r.spin);
  r.slider->setValue(toSlider(i, behavior_[i]));
  r.spin->setValue(behavior_[i]);
}

void BehaviorPanel::setReadOnly(bool read_only) {
  read_only_ = read_only;
  for (Row& r : rows_) {
    r.slider->setEnabled(!read_only);
    r.spin->setReadOnly(read_only);
    r.spin->setButtonSymbols(read_only ? QAbstractSpinBox::NoButtons
                                       : QAbstractSpinBox::UpDownArrows);
    r.name->setEnabled(!read_only);
  }
  for (QToolButton* b : edit_buttons_) b->setEnabled(!read_only);
  load_->setEnabled(!read_only);
  banner_->setVisible(read_only);
}

void BehaviorPanel::commit(int i, double value) {
  if (!have_schema_) return;
  if (read_only_) {
    showRow(i);  // undo whatever the widget shows
    return;
  }
  control::Behavior b = behavior_;
  b[i] = rounded(i, value);
  b = schema_.clamp(b);
  const bool changed = b[i] != behavior_[i];
  behavior_ = b;
  showRow(i);
  updateMarks();
  if (changed) emit behaviorEdited(behavior_);
}

void BehaviorPanel::apply(const std::vector<int>& params, Target target) {
  if (!have_schema_ || read_only_ || params.empty()) return;
  control::Behavior b = behavior_;
  for (int i : params) {
    if (i < 0 || i >= control::kBehaviorSize) continue;
    const auto& l = schema_.limits(i);
    b[i] = target == Target::Default ? l.def : target == Target::Min ? l.min : l.max;
  }
  const bool changed = b != behavior_;
  behavior_ = b;
  for (int i : params) {
    if (i >= 0 && i < control::kBehaviorSize) showRow(i);
  }
  updateMarks();
  if (changed) emit behaviorEdited(behavior_);
}

std::vector<int> BehaviorPanel::selectedParams() const {
  std::vector<int> out;
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    if (rows_[i].name->isChecked()) out.push_back(i);
  }
  return out;
}

bool BehaviorPanel::isMarkedModified(int i) const {
  return i >= 0 && i < control::kBehaviorSize && rows_[i].name->font().bold();
}

void BehaviorPanel::updateMarks() {
  if (!have_schema_) return;
  int differing = 0;
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    Row& r = rows_[i];
    const double def = schema_.limits(i).def;
    const bool modified = std::abs(behavior_[i] - def) > 0.5 * std::pow(10.0, -r.decimals);
    differing += modified;
    QFont f = r.name->font();
    if (f.bold() == modified) continue;
    f.setBold(modified);
    r.name->setFont(f);
    r.spin->setStyleSheet(
        modified ? QString("QDoubleSpinBox { color: %1; font-weight: bold; }").arg(kModifiedColour)
                 : QString());
    r.name->setStyleSheet(modified ? QString("QCheckBox { color: %1; }").arg(kModifiedColour)
                                   : QString());
  }
  status_->setText(differing == 0 ? tr("All parameters at their defaults.")
                   : differing == 1
                       ? tr("1 parameter differs from its default (bold).")
                       : tr("%1 parameters differ from their defaults (bold).").arg(differing));
}

int BehaviorPanel::toSlider(int i, double v) const {
  const auto& l = schema_.limits(i);
  const double span = l.max - l.min;
  if (span <= 0.0) return 0;
  return static_cast<int>(std::lround((v - l.min) / span * kSliderSteps));
}

double BehaviorPanel::fromSlider(int i, int pos) const {
  const auto& l = schema_.limits(i);
  return rounded(i, l.min + (l.max - l.min) * pos / kSliderSteps);
}

double BehaviorPanel::rounded(int i, double v) const {
  const double scale = std::pow(10.0, rows_[i].decimals);
  return std::round(v * scale) / scale;
}

bool BehaviorPanel::savePreset(const QString& file, QString* message) const {
  if (!have_schema_) {
    if (message) *message = tr("No robot loaded.");
    return false;
  }
  QFile f(file);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) {
    if (message) *message = tr("Cannot write %1: %2").arg(file, f.errorString());
    return false;
  }
  QTextStream out(&f);
  out << "# EBBA behavior preset (thesis Appendix parameters)\n";
  out << QString::fromStdString(schema_.toPresetYaml(behavior_));
  out.flush();
  if (f.error() != QFile::NoError) {
    if (message) *message = tr("Cannot write %1: %2").arg(file, f.errorString());
    return false;
  }
  return true;
}

bool BehaviorPanel::loadPreset(const QString& file, QString* message) {
  if (!have_schema_ || read_only_) {
    if (message) *message = read_only_ ? tr("Read-only in autonomous mode.") : tr("No robot.");
    return false;
  }
  control::Behavior b;
  std::vector<control::ClampReport> clamped;
  try {
    b = schema_.loadPreset(file.toStdString(), &clamped);
  } catch (const std::exception& e) {
    if (message) *message = QString::fromUtf8(e.what());
    return false;
  }
  if (message) {
    message->clear();
    for (const auto& c : clamped) {
      *message += tr("%1: %2 clamped to %3\n")
                      .arg(QString::fromStdString(c.name))
                      .arg(c.requested)
                      .arg(c.applied);
    }
  }
  const bool changed = b != behavior_;
  behavior_ = b;
  for (int i = 0; i < control::kBehaviorSize; ++i) showRow(i);
  updateMarks();
  if (changed) emit behaviorEdited(behavior_);
  return true;
}

void BehaviorPanel::onSavePreset() {
  const QString file = QFileDialog::getSaveFileName(this, tr("Save behavior preset"), preset_dir_,
                                                    tr("Behavior presets (*.yaml *.yml)"));
  if (file.isEmpty()) return;
  QString message;
  if (!savePreset(file, &message))
    QMessageBox::warning(this, tr("Save preset"), message);
  else
    preset_dir_ = QFileInfo(file).absolutePath();
}

void BehaviorPanel::onLoadPreset() {
  const QString file = QFileDialog::getOpenFileName(this, tr("Load behavior preset"), preset_dir_,
                                                    tr("Behavior presets (*.yaml *.yml);;All (*)"));
  if (file.isEmpty()) return;
  QString message;
  if (!loadPreset(file, &message)) {
    QMessageBox::warning(this, tr("Load preset"), tr("%1 was not loaded:\n%2").arg(file, message));
    return;
  }
  preset_dir_ = QFileInfo(file).absolutePath();
  if (!message.isEmpty()) {
    QMessageBox::information(this, tr("Load preset"), tr("Values out of range:\n%1").arg(message));
  }
}

}  // namespace ebba::widgets
