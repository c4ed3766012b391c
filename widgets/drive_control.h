// DriveControl: manual velocity commands (vx, vy in m/s, vrot in deg/s) from the keyboard
// (W/S or Up/Down forward, A/D strafe, Q/E or Left/Right turn, Space stop), on the widgets it is
// attached to or window-wide, and from a gamepad when Qt Gamepad is available. It shows whether
// the drive keys are armed (would drive the robot now).
#pragma once

#include <QPointer>
#include <QWidget>
#include <set>
#include <vector>

class QDoubleSpinBox;
class QKeyEvent;
class QLabel;
class QGamepad;
class QToolButton;

namespace ebba::widgets {

class DriveControl : public QWidget {
  Q_OBJECT
 public:
  explicit DriveControl(QWidget* parent = nullptr);

  // Takes the keys of target (e.g. the 3D view) while it has the focus; several targets allowed.
  void attachTo(QWidget* target);
  void detachFrom(QWidget* target);

  // Window-wide driving: the drive keys drive whichever widget of window has the focus, except
  // while a text field is being edited (isTextEditing) and except the arrows a focused spin box,
  // slider or list needs (focusNeedsKey). Releases of held keys are always taken, so a key
  // released in a text field never leaves the robot driving. One window at a time.
  void routeKeysFrom(QWidget* window);

  // For a window that routes keys itself (e.g. from keyPressEvent): feeds one KeyPress or
  // KeyRelease; true if it was a drive key (consumed; auto-repeats are consumed and ignored).
  // It does not look at the focus: ask focusNeedsKey first.
  bool handleKey(QKeyEvent* event);
  // Whether focus is a text field being edited (a line edit, an editable combo, a text edit that
  // is not read-only), where letters and Space are text. Numeric spin boxes are not: letters
  // are no input there, so W still drives after typing a number.
  static bool isTextEditing(QWidget* focus);
  // Whether focus needs key for itself: any key while text is being edited, the arrows in a spin
  // box, slider, list or table, nothing in buttons (Space always stops the robot).
  static bool focusNeedsKey(QWidget* focus, int key);

  // Whether the drive keys would drive now: routed window-wide from an active window whose focus
  // does not need them, or an attached target has the focus.
  bool isArmed() const { return armed_; }

  // The folding section with the maxima (folded at first; its toggle shows their values).
  void setLimitsVisible(bool visible);
  bool limitsVisible() const;

  // Command at full deflection.
  void setMaxima(double vx_mps, double vy_mps, double vrot_dps);
  double maxVx() const;
  double maxVy() const;
  double maxVrot() const;

  double vx() const { return vx_; }
  double vy() const { return vy_; }
  double vrot() const { return vrot_; }

  // While another source drives the robot (the trajectory follower of the autonomous modes,
  // thesis 5.3.1), the Command line shows that source's command, named, instead of the
  // operator's zero; nothing is sent. clearExternalCommand gives the line back to the operator.
  void showExternalCommand(const QString& source, double vx_mps, double vy_mps, double vrot_dps);
  void clearExternalCommand();
  bool showsExternalCommand() const { return !external_source_.isEmpty(); }
  QString commandText() const;
  bool gamepadConnected() const;

 public slots:
  // Zero command (emits it and stopRequested).
  void stop();

 signals:
  void velocityCommand(double vx_mps, double vy_mps, double vrot_dps);
  void stopRequested();
  void armedChanged(bool armed);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  // true if the key is one of the driving keys.
  bool setHeld(int key, bool pressed);
  bool isHeld(int key) const;
  void updateArmed();
  void recompute();
  void setCommand(double vx, double vy, double vrot);
  void updateCommandLine();
  void setupGamepad();
  void showLimits();

  std::set<int> held_;  // driving directions held (see handleKey)
  double vx_ = 0.0, vy_ = 0.0, vrot_ = 0.0;
  double pad_x_ = 0.0, pad_y_ = 0.0, pad_rot_ = 0.0;  // -1..1
  QString external_source_;  // empty: the Command line shows the operator's command
  double ext_vx_ = 0.0, ext_vy_ = 0.0, ext_vrot_ = 0.0;
  QDoubleSpinBox* max_vx_ = nullptr;
  QDoubleSpinBox* max_vy_ = nullptr;
  QDoubleSpinBox* max_vrot_ = nullptr;
  QLabel* command_ = nullptr;
  QLabel* gamepad_ = nullptr;
  QLabel* armed_label_ = nullptr;
  QWidget* limits_ = nullptr;
  QToolButton* limits_toggle_ = nullptr;
  QObject* router_ = nullptr;  // the application-wide key filter of routeKeysFrom
  QPointer<QWidget> routed_window_;
  std::vector<QPointer<QWidget>> targets_;
  bool armed_ = false;
  QGamepad* pad_ = nullptr;
};

}  // namespace ebba::widgets
