#include "widgets/drive_control.h"

#include <QAbstractItemView>
#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QFormLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTextEdit>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <functional>

#include "widgets/input_safety.h"

#ifdef EBBA_HAVE_GAMEPAD
#include <QGamepad>
#include <QGamepadManager>
#endif

namespace ebba::widgets {

namespace {

// Driving directions (values in held_).
enum Dir { kForward, kBack, kLeft, kRight, kTurnLeft, kTurnRight };
constexpr double kDeadZone = 0.15;

int directionOf(int key) {
  switch (key) {
    case Qt::Key_W:
    case Qt::Key_Up:
      return kForward;
    case Qt::Key_S:
    case Qt::Key_Down:
      return kBack;
    case Qt::Key_A:
      return kLeft;
    case Qt::Key_D:
      return kRight;
    case Qt::Key_Q:
    case Qt::Key_Left:
      return kTurnLeft;
    case Qt::Key_E:
    case Qt::Key_Right:
      return kTurnRight;
    default:
      return -1;
  }
}

double deadZone(double v) {
  return std::abs(v) < kDeadZone ? 0.0 : v;
}

bool isArrow(int key) {
  return key == Qt::Key_Up || key == Qt::Key_Down || key == Qt::Key_Left || key == Qt::Key_Right;
}

// Application-wide key filter of DriveControl::routeKeysFrom (app filters see a key before the
// focus widget does).
class KeyRouter : public QObject {
 public:
  using Handler = std::function<bool(QObject*, QEvent*)>;
  KeyRouter(QObject* parent, Handler handler) : QObject(parent), handler_(std::move(handler)) {}

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override { return handler_(watched, event); }

 private:
  Handler handler_;
};

}  // namespace

bool DriveControl::isTextEditing(QWidget* focus) {
  if (!focus) return false;
  if (auto* edit = qobject_cast<QLineEdit*>(focus)) {
    // The line edit of a spin box holds numbers (letters are no input there); that of an
    // editable combo box is text.
    if (qobject_cast<QAbstractSpinBox*>(edit->parentWidget())) return false;
    return !edit->isReadOnly();
  }
  if (auto* combo = qobject_cast<QComboBox*>(focus)) return combo->isEditable();
  if (auto* text = qobject_cast<QTextEdit*>(focus)) return !text->isReadOnly();
  if (auto* plain = qobject_cast<QPlainTextEdit*>(focus)) return !plain->isReadOnly();
  return false;
}

bool DriveControl::focusNeedsKey(QWidget* focus, int key) {
  if (!focus) return false;
  if (isTextEditing(focus)) return true;
  if (!isArrow(key)) return false;
  QWidget* w = focus;
  if (qobject_cast<QAbstractSpinBox*>(w->parentWidget())) w = w->parentWidget();
  return qobject_cast<QAbstractSpinBox*>(w) || qobject_cast<QAbstractSlider*>(w) ||
         qobject_cast<QAbstractItemView*>(w);
}

DriveControl::DriveControl(QWidget* parent) : QWidget(parent) {
  setObjectName("driveControl");
  setFocusPolicy(Qt::StrongFocus);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* form = new QFormLayout;
  form->setVerticalSpacing(3);
  auto spin = [&](const char* name, double max, double value, double step, const QString& unit,
                  const QString& tip) {
    auto* s = new QDoubleSpinBox;
    s->setObjectName(name);
    s->setRange(0.0, max);
    s->setDecimals(unit == "deg/s" ? 1 : 3);
    s->setSingleStep(step);
    s->setValue(value);
    s->setSuffix(" " + unit);
    s->setToolTip(tip);
    connect(s, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, [this](double) {
      recompute();
      showLimits();
    });
    return s;
  };
  // Defaults after the thesis' trajectory follower (5.3.1): up to 0.15 m/s and 10 deg/s.
  max_vx_ = spin("driveMaxVx", 2.0, 0.15, 0.01, "m/s", tr("forward speed at full deflection"));
  max_vy_ = spin("driveMaxVy", 2.0, 0.10, 0.01, "m/s", tr("lateral speed at full deflection"));
  max_vrot_ = spin("driveMaxVrot", 180.0, 10.0, 1.0, "deg/s", tr("turn rate at full deflection"));
  // The limits fold away (a settings section; the toggle shows their values), so that the drive
  // control leaves the behavior panel room in a short window.
  limits_toggle_ = new QToolButton;
  limits_toggle_->setObjectName("driveLimitsToggle");
  limits_toggle_->setCheckable(true);
  limits_toggle_->setAutoRaise(true);
  limits_toggle_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  limits_toggle_->setFocusPolicy(Qt::TabFocus);
  limits_toggle_->setToolTip(tr("Speeds at full deflection of keys and stick"));
  connect(limits_toggle_, &QToolButton::toggled, this, &DriveControl::setLimitsVisible);
  layout->addWidget(limits_toggle_);
  limits_ = new QWidget;
  limits_->setObjectName("driveLimits");
  auto* limits_form = new QFormLayout(limits_);
  limits_form->setContentsMargins(0, 0, 0, 0);
  limits_form->setVerticalSpacing(3);
  limits_form->addRow(tr("Max. vx"), max_vx_);
  limits_form->addRow(tr("Max. vy"), max_vy_);
  limits_form->addRow(tr("Max. vrot"), max_vrot_);
  layout->addWidget(limits_);
  command_ = new QLabel;
  command_->setObjectName("driveCommand");
  command_->setToolTip(tr("The velocity command being sent"));
  form->addRow(tr("Command"), command_);
  gamepad_ = new QLabel(tr("not available"));
  gamepad_->setObjectName("driveGamepad");
  form->addRow(tr("Gamepad"), gamepad_);
  layout->addLayout(form);

  armed_label_ = new QLabel;
  armed_label_->setObjectName("driveArmed");
  armed_label_->setToolTip(
      tr("Whether the drive keys move the robot now (not while typing in a text field)"));
  layout->addWidget(armed_label_);
  auto* keys = new QLabel(tr("W/S ↑/↓ forward · A/D strafe · Q/E ←/→ turn · Space stop"));
  keys->setWordWrap(true);
  keys->setStyleSheet("color: #666;");
  layout->addWidget(keys);
  auto* stop_button = new QPushButton(tr("Stop"));
  stop_button->setObjectName("driveStop");
  stop_button->setToolTip(tr("Zero velocity command (Space)"));
  stop_button->setStyleSheet(
      "QPushButton { color: white; background: #c9302c; "
      "font-weight: bold; padding: 4px; }");
  connect(stop_button, &QPushButton::clicked, this, &DriveControl::stop);
  layout->addWidget(stop_button);
  layout->addStretch(1);

  attachTo(this);
  setCommand(0.0, 0.0, 0.0);
  setupGamepad();
  setLimitsVisible(false);
  guardWheel(this);
  connect(qApp, &QApplication::focusChanged, this, [this] { updateArmed(); });
  connect(qApp, &QGuiApplication::applicationStateChanged, this, [this] { updateArmed(); });
  updateArmed();
}

void DriveControl::attachTo(QWidget* target) {
  if (!target) return;
  target->installEventFilter(this);
  if (target != this) targets_.push_back(target);
  updateArmed();
}

void DriveControl::detachFrom(QWidget* target) {
  if (!target) return;
  target->removeEventFilter(this);
  targets_.erase(std::remove(targets_.begin(), targets_.end(), target), targets_.end());
  updateArmed();
}

void DriveControl::routeKeysFrom(QWidget* window) {
  routed_window_ = window;
  if (!router_) {
    router_ = new KeyRouter(this, [this](QObject* watched, QEvent* event) {
      if (event->type() != QEvent::KeyPress && event->type() != QEvent::KeyRelease) return false;
      auto* w = qobject_cast<QWidget*>(watched);
      if (!w || !routed_window_ || (w != routed_window_ && !routed_window_->isAncestorOf(w)))
        return false;
      auto* key = static_cast<QKeyEvent*>(event);
      // A held key's release is always the drive's, wherever the focus went meanwhile.
      const bool release_of_held = event->type() == QEvent::KeyRelease && isHeld(key->key());
      if (!release_of_held && focusNeedsKey(QApplication::focusWidget(), key->key())) return false;
      return handleKey(key);
    });
    qApp->installEventFilter(router_);
  }
  updateArmed();
}

bool DriveControl::handleKey(QKeyEvent* key) {
  if (!key || (key->type() != QEvent::KeyPress && key->type() != QEvent::KeyRelease)) return false;
  if (key->modifiers() & (Qt::ControlModifier | Qt::AltModifier)) return false;
  const bool pressed = key->type() == QEvent::KeyPress;
  if (key->key() == Qt::Key_Space) {
    if (pressed && !key->isAutoRepeat()) stop();
    return true;
  }
  if (directionOf(key->key()) < 0) return false;
  if (!key->isAutoRepeat()) setHeld(key->key(), pressed);
  return true;  // held keys: ignore the auto-repeat
}

bool DriveControl::isHeld(int key) const {
  const int dir = directionOf(key);
  return dir >= 0 && held_.count(dir) > 0;
}

void DriveControl::updateArmed() {
  QWidget* focus = QApplication::focusWidget();
  bool armed = false;
  QString why = tr("click the 3D view to drive");
  if (focus) {
    for (const auto& t : targets_) {
      if (t && (t == focus || t->isAncestorOf(focus))) armed = true;
    }
  }
  if (!armed && routed_window_) {
    const bool active = routed_window_->isActiveWindow();
    if (active && focus && isTextEditing(focus)) {
      why = tr("typing in a text field");
    } else if (active) {
      armed = true;
    } else {
      why = tr("the window is not active");
    }
  }
  armed_label_->setText(armed ? tr("● Drive keys armed") : tr("○ Drive keys off: %1").arg(why));
  armed_label_->setStyleSheet(armed ? "QLabel { color: #1e7b34; font-weight: bold; }"
                                    : "QLabel { color: #777; }");
  if (!armed && !held_.empty()) {
    // Disarmed while a key is held (focus into a text field, another window): stop driving.
    held_.clear();
    recompute();
  }
  if (armed != armed_) {
    armed_ = armed;
    emit armedChanged(armed_);
  }
}

void DriveControl::setLimitsVisible(bool visible) {
  limits_->setVisible(visible);
  const QSignalBlocker block(limits_toggle_);
  limits_toggle_->setChecked(visible);
  limits_toggle_->setArrowType(visible ? Qt::DownArrow : Qt::RightArrow);
  showLimits();
  layout()->invalidate();
  updateGeometry();
}

bool DriveControl::limitsVisible() const {
  return !limits_->isHidden();
}

void DriveControl::showLimits() {
  if (!limits_toggle_) return;
  limits_toggle_->setText(tr("Limits %1 · %2 m/s · %3 deg/s")
                              .arg(max_vx_->value(), 0, 'f', 2)
                              .arg(max_vy_->value(), 0, 'f', 2)
                              .arg(max_vrot_->value(), 0, 'f', 0));
}

void DriveControl::setMaxima(double vx, double vy, double vrot) {
  max_vx_->setValue(vx);
  max_vy_->setValue(vy);
  max_vrot_->setValue(vrot);
}

double DriveControl::maxVx() const {
  return max_vx_->value();
}
double DriveControl::maxVy() const {
  return max_vy_->value();
}
double DriveControl::maxVrot() const {
  return max_vrot_->value();
}

bool DriveControl::eventFilter(QObject* watched, QEvent* event) {
  switch (event->type()) {
    case QEvent::KeyPress:
    case QEvent::KeyRelease: {
      auto* key = static_cast<QKeyEvent*>(event);
      // Keys typed into the maxima spin boxes stay theirs.
      if (qobject_cast<QDoubleSpinBox*>(watched)) break;
      if (handleKey(key)) return true;
      break;
    }
    case QEvent::FocusOut:
      // The release would go elsewhere: do not keep driving.
      if (!held_.empty()) {
        held_.clear();
        recompute();
      }
      break;
    default:
      break;
  }
  return QWidget::eventFilter(watched, event);
}

bool DriveControl::setHeld(int key, bool pressed) {
  const int dir = directionOf(key);
  if (dir < 0) return false;
  if (pressed)
    held_.insert(dir);
  else
    held_.erase(dir);
  recompute();
  return true;
}

void DriveControl::recompute() {
  auto axis = [this](int plus, int minus) {
    return (held_.count(plus) ? 1.0 : 0.0) - (held_.count(minus) ? 1.0 : 0.0);
  };
  double x = axis(kForward, kBack), y = axis(kLeft, kRight), r = axis(kTurnLeft, kTurnRight);
  if (held_.empty()) x = pad_x_, y = pad_y_, r = pad_rot_;  // keys win over the gamepad
  setCommand(x * maxVx(), y * maxVy(), r * maxVrot());
}

void DriveControl::setCommand(double vx, double vy, double vrot) {
  const bool changed = vx != vx_ || vy != vy_ || vrot != vrot_;
  vx_ = vx;
  vy_ = vy;
  vrot_ = vrot;
  updateCommandLine();
  if (changed) emit velocityCommand(vx_, vy_, vrot_);
}

void DriveControl::showExternalCommand(const QString& source, double vx_mps, double vy_mps,
                                       double vrot_dps) {
  if (source == external_source_ && vx_mps == ext_vx_ && vy_mps == ext_vy_ &&
      vrot_dps == ext_vrot_) {
    return;
  }
  external_source_ = source.isEmpty() ? tr("external") : source;
  ext_vx_ = vx_mps;
  ext_vy_ = vy_mps;
  ext_vrot_ = vrot_dps;
  updateCommandLine();
}

void DriveControl::clearExternalCommand() {
  if (external_source_.isEmpty()) return;
  external_source_.clear();
  updateCommandLine();
}

QString DriveControl::commandText() const {
  return command_->text();
}

void DriveControl::updateCommandLine() {
  const bool external = !external_source_.isEmpty();
  const QString text = QStringLiteral("vx %1 m/s, vy %2 m/s, vrot %3 deg/s")
                           .arg(external ? ext_vx_ : vx_, 0, 'f', 2)
                           .arg(external ? ext_vy_ : vy_, 0, 'f', 2)
                           .arg(external ? ext_vrot_ : vrot_, 0, 'f', 1);
  command_->setText(external ? QStringLiteral("%1: %2").arg(external_source_, text) : text);
  command_->setToolTip(external ? tr("The %1's velocity command in force (the drive keys take "
                                     "over when pressed)")
                                      .arg(external_source_)
                                : tr("The velocity command being sent"));
}

void DriveControl::stop() {
  held_.clear();
  pad_x_ = pad_y_ = pad_rot_ = 0.0;
  vx_ = vy_ = vrot_ = 1.0;  // force the emission of the zero command
  setCommand(0.0, 0.0, 0.0);
  emit stopRequested();
}

bool DriveControl::gamepadConnected() const {
#ifdef EBBA_HAVE_GAMEPAD
  return pad_ && pad_->isConnected();
#else
  return false;
#endif
}

void DriveControl::setupGamepad() {
#ifdef EBBA_HAVE_GAMEPAD
  auto* manager = QGamepadManager::instance();
  auto use = [this, manager] {
    const QList<int> pads = manager->connectedGamepads();
    if (pads.isEmpty()) {
      gamepad_->setText(tr("none connected"));
      return;
    }
    if (!pad_) {
      pad_ = new QGamepad(pads.first(), this);
      // Left stick: forward / lateral, right stick: turn (stick up and left are negative).
      connect(pad_, &QGamepad::axisLeftYChanged, this, [this](double v) {
        pad_x_ = -deadZone(v);
        recompute();
      });
      connect(pad_, &QGamepad::axisLeftXChanged, this, [this](double v) {
        pad_y_ = -deadZone(v);
        recompute();
      });
      connect(pad_, &QGamepad::axisRightXChanged, this, [this](double v) {
        pad_rot_ = -deadZone(v);
        recompute();
      });
      connect(pad_, &QGamepad::buttonBChanged, this, [this](bool down) {
        if (down) stop();
      });
    } else {
      pad_->setDeviceId(pads.first());
    }
    gamepad_->setText(pad_->name().isEmpty() ? tr("connected") : pad_->name());
  };
  connect(manager, &QGamepadManager::connectedGamepadsChanged, this, use);
  use();
#endif
}

}  // namespace ebba::widgets
