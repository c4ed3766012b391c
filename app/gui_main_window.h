// MainWindow: the operator station's window. It shows the Station's latest snapshot in the 3D
// view and posts user actions to the Station; the simulation runs in the StationRunner's
// worker thread and the GUI never waits for it.
#pragma once

#include <QMainWindow>
#include <QTimer>
#include <memory>

#include "app/station.h"
#include "app/station_runner.h"

namespace ebba::widgets {
class SceneView;
}

namespace ebba::app {

struct StationWindowOptions {
  std::string robot = "hexapod";
  std::string track = "flat";
  bool gl = true;
  double speed = 1.0;  // 0 = as fast as possible
};

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(const StationWindowOptions& options, QWidget* parent = nullptr);
  ~MainWindow() override;

  Station& station() { return *station_; }
  StationRunner& runner() { return *runner_; }
  widgets::SceneView* sceneView() const { return view_; }

 signals:
  // Emitted from the GUI thread after each refresh with the simulated time shown.
  void refreshed(double sim_time);

 private slots:
  void refresh();

 private:
  void keyPressEvent(QKeyEvent* e) override;

  std::unique_ptr<Station> station_;
  std::unique_ptr<StationRunner> runner_;
  widgets::SceneView* view_ = nullptr;
  QTimer timer_;
};

}  // namespace ebba::app
