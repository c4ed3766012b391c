// SceneView: the 3D view of the station. Holds the OpenSceneGraph widget where an OpenGL context
// can be made, and otherwise a notice saying why there is no 3D view; the rest of the station
// works either way.
#pragma once

#include <QWidget>
#include <memory>

#include "sim/snapshot.h"

class QLabel;

namespace ebba::widgets {

class OsgWidget;

enum class CameraMode { Follow, Orbit, Top };

class SceneView : public QWidget {
  Q_OBJECT
 public:
  // gl: false forces the notice instead of the 3D view (e.g. EBBA_NO_GL=1, tests).
  explicit SceneView(QWidget* parent = nullptr, bool gl = true);

  // Shows this snapshot at the next repaint; cheap, callable at any rate.
  void setSnapshot(std::shared_ptr<const sim::Snapshot> snapshot);
  void setOverlayText(const QString& text);
  void setCameraMode(CameraMode mode);
  CameraMode cameraMode() const;
  bool hasGl() const { return gl_ != nullptr; }
  int framesRendered() const;
  double renderSeconds() const;
  QImage grabView();  // the rendered 3D image (or the notice)

  // Whether this process can create an OpenGL context at all.
  static bool openGlAvailable(QString* why = nullptr);

 private:
  OsgWidget* gl_ = nullptr;
  QLabel* notice_ = nullptr;
};

}  // namespace ebba::widgets
