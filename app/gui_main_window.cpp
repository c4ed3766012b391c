#include "app/gui_main_window.h"

#include <QKeyEvent>
#include <QStatusBar>

#include "widgets/scene_view.h"

namespace ebba::app {

MainWindow::MainWindow(const StationWindowOptions& options, QWidget* parent) : QMainWindow(parent) {
  setObjectName("ebbaStationWindow");
  station_ = std::make_unique<Station>(loadScenario(options.robot, options.track));
  runner_ = std::make_unique<StationRunner>(*station_);
  runner_->setSpeed(options.speed);
  setWindowTitle(QString("EBBA operator station - %1 on %2")
                     .arg(QString::fromStdString(station_->scenario().robot->name),
                          QString::fromStdString(station_->scenario().track->name)));
  view_ = new widgets::SceneView(this, options.gl);
  view_->setObjectName("sceneView");
  setCentralWidget(view_);
  statusBar()->showMessage(tr("Keys: F follow camera, O orbit, T top view, Space pause"));
  view_->setSnapshot(station_->snapshot());
  // Redraw at display rate from the latest snapshot; never per simulation step.
  timer_.setInterval(16);
  connect(&timer_, &QTimer::timeout, this, &MainWindow::refresh);
  timer_.start();
  runner_->start();
}

MainWindow::~MainWindow() {
  runner_->stop();
}

void MainWindow::refresh() {
  auto snap = station_->snapshot();
  view_->setSnapshot(snap);
  const double rtf = runner_->realTimeFactor();
  view_->setOverlayText(QString("t = %1 s   real-time factor %2   %3   mode: manual")
                            .arg(snap->time_s, 0, 'f', 2)
                            .arg(rtf, 0, 'f', 2)
                            .arg(runner_->paused() ? "PAUSED" : "running"));
  emit refreshed(snap->time_s);
}

void MainWindow::keyPressEvent(QKeyEvent* e) {
  switch (e->key()) {
    case Qt::Key_F:
      view_->setCameraMode(widgets::CameraMode::Follow);
      break;
    case Qt::Key_O:
      view_->setCameraMode(widgets::CameraMode::Orbit);
      break;
    case Qt::Key_T:
      view_->setCameraMode(widgets::CameraMode::Top);
      break;
    case Qt::Key_Space:
      runner_->setPaused(!runner_->paused());
      break;
    default:
      QMainWindow::keyPressEvent(e);
  }
}

}  // namespace ebba::app
