// RunControl: how the station runs: control mode (manual / autonomous case-based / model-based),
// learning, robot and track, pause, single step, simulation speed, reset to the path and path
// following. Setters only show; signals report what the operator chose.
#pragma once

#include <QStringList>
#include <QWidget>

class QCheckBox;
class QComboBox;
class QPushButton;
class QToolButton;

namespace ebba::widgets {

class RunControl : public QWidget {
  Q_OBJECT
 public:
  enum class Mode { Manual = 0, AutonomousCaseBased = 1, AutonomousModelBased = 2 };
  Q_ENUM(Mode)

  explicit RunControl(QWidget* parent = nullptr);

  void setMode(Mode mode);
  Mode mode() const;
  void setLearning(bool on);
  // The shipped robots by name; `current` (a name or a robot folder) is selected, and a folder
  // that is not a shipped robot gets an entry of its own (its folder name, the path as tooltip).
  void setRobots(const QStringList& robots, const QString& current = {});
  // Adds the robot folder `dir` (if it is not listed yet) and selects it, without a signal.
  void addRobotFolder(const QString& dir);
  // The selected robot: a shipped robot's name or a robot folder's path.
  QString robot() const;
  void setTracks(const QStringList& tracks, const QString& current = {});
  void setPaused(bool paused);
  bool isPaused() const;
  // factor: 1, 2, 5, 10 or 0 (as fast as possible); other values select the nearest entry.
  void setSpeed(double factor);
  double speed() const;
  void setFollowPath(bool on);

  QComboBox* modeCombo() const { return mode_; }
  QComboBox* speedCombo() const { return speed_; }
  QComboBox* robotCombo() const { return robot_; }
  QComboBox* trackCombo() const { return track_; }

 signals:
  void modeChanged(ebba::widgets::RunControl::Mode mode);
  void learningToggled(bool on);
  void robotSelected(const QString& robot);
  void trackSelected(const QString& track);
  void pauseToggled(bool paused);
  void stepRequested();
  // Simulated seconds per real second; 0 = as fast as possible.
  void speedChanged(double factor);
  void resetToPathRequested();
  void followPathToggled(bool on);

 private:
  QComboBox* mode_ = nullptr;
  QCheckBox* learning_ = nullptr;
  QComboBox* robot_ = nullptr;
  QComboBox* track_ = nullptr;
  QToolButton* pause_ = nullptr;
  QToolButton* step_ = nullptr;
  QComboBox* speed_ = nullptr;
  QPushButton* reset_ = nullptr;
  QCheckBox* follow_ = nullptr;
};

}  // namespace ebba::widgets
