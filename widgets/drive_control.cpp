#include "widgets/drive_control.h"

#include <QDoubleSpinBox>
#include <QEvent>
#include <QFormLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>
#include <cmath>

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

}  // namespace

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
    connect(s, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            [this](double) { recompute(); });
    return s;
  };
  // Defaults after the thesis' trajectory follower (5.3.1): up to 0.15 m/s and 10 deg/s.
  max_vx_ = spin("driveMaxVx", 2.0, 0.15, 0.01, "m/s", tr("forward speed at full deflection"));
  max_vy_ = spin("driveMaxVy", 2.0, 0.10, 0.01, "m/s", tr("lateral speed at full deflection"));
  max_vrot_ = spin("driveMaxVrot", 180.0, 10.0, 1.0, "deg/s", tr("turn rate at full deflection"));
  form->addRow(tr("Max. vx"), max_vx_);
  form->addRow(tr("Max. vy"), max_vy_);
  form->addRow(tr("Max. vrot"), max_vrot_);
  command_ = new QLabel;
  command_->setObjectName("driveCommand");
  command_->setToolTip(tr("The velocity command being sent"));
  form->addRow(tr("Command"), command_);
  gamepad_ = new QLabel(tr("not available"));
  gamepad_->setObjectName("driveGamepad");
  form->addRow(tr("Gamepad"), gamepad_);
  layout->addLayout(form);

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
}

void DriveControl::attachTo(QWidget* target) {
  if (target) target->installEventFilter(this);
}

void DriveControl::detachFrom(QWidget* target) {
  if (target) target->removeEventFilter(this);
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
      if (key->modifiers() & (Qt::ControlModifier | Qt::AltModifier)) break;
      if (key->key() == Qt::Key_Space) {
        if (event->type() == QEvent::KeyPress && !key->isAutoRepeat()) stop();
        return true;
      }
      if (directionOf(key->key()) < 0) break;
      if (!key->isAutoRepeat()) handleKey(key->key(), event->type() == QEvent::KeyPress);
      return true;  // held keys: ignore the auto-repeat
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

bool DriveControl::handleKey(int key, bool pressed) {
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
  command_->setText(QStringLiteral("vx %1 m/s, vy %2 m/s, vrot %3 deg/s")
                        .arg(vx, 0, 'f', 2)
                        .arg(vy, 0, 'f', 2)
                        .arg(vrot, 0, 'f', 1));
  if (changed) emit velocityCommand(vx_, vy_, vrot_);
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
