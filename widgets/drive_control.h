// DriveControl: manual velocity commands (vx, vy in m/s, vrot in deg/s) from the keyboard
// (W/S or Up/Down forward, A/D strafe, Q/E or Left/Right turn, Space stop) on any widget it is
// attached to, and from a gamepad when Qt Gamepad is available.
#pragma once

#include <QWidget>
#include <set>

class QDoubleSpinBox;
class QLabel;
class QGamepad;

namespace ebba::widgets {

class DriveControl : public QWidget {
  Q_OBJECT
 public:
  explicit DriveControl(QWidget* parent = nullptr);

  // Takes the keys of target (e.g. the 3D view) while it has the focus; several targets allowed.
  void attachTo(QWidget* target);
  void detachFrom(QWidget* target);

  // Command at full deflection.
  void setMaxima(double vx_mps, double vy_mps, double vrot_dps);
  double maxVx() const;
  double maxVy() const;
  double maxVrot() const;

  double vx() const { return vx_; }
  double vy() const { return vy_; }
  double vrot() const { return vrot_; }
  bool gamepadConnected() const;

 public slots:
  // Zero command (emits it and stopRequested).
  void stop();

 signals:
  void velocityCommand(double vx_mps, double vy_mps, double vrot_dps);
  void stopRequested();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  // true if the key is one of the driving keys.
  bool handleKey(int key, bool pressed);
  void recompute();
  void setCommand(double vx, double vy, double vrot);
  void setupGamepad();

  std::set<int> held_;  // driving directions held (see handleKey)
  double vx_ = 0.0, vy_ = 0.0, vrot_ = 0.0;
  double pad_x_ = 0.0, pad_y_ = 0.0, pad_rot_ = 0.0;  // -1..1
  QDoubleSpinBox* max_vx_ = nullptr;
  QDoubleSpinBox* max_vy_ = nullptr;
  QDoubleSpinBox* max_vrot_ = nullptr;
  QLabel* command_ = nullptr;
  QLabel* gamepad_ = nullptr;
  QGamepad* pad_ = nullptr;
};

}  // namespace ebba::widgets
