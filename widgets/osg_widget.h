// OsgWidget: OpenSceneGraph in a QOpenGLWidget (single-threaded embedded viewer, scene made
// after initializeGL, devicePixelRatio honoured). It turns snapshots into an OSG scene: the
// static terrain once, the robot's shapes as transforms updated per frame, path and contacts.
#pragma once

#include <QOpenGLWidget>
#include <memory>
#include <osg/ref_ptr>
#include <vector>

#include "sim/snapshot.h"
#include "widgets/mesh_cache.h"

namespace osg {
class Group;
class MatrixTransform;
class Geode;
class Camera;
}  // namespace osg
namespace osgViewer {
class Viewer;
class GraphicsWindowEmbedded;
}  // namespace osgViewer
namespace osgGA {
class OrbitManipulator;
}
namespace osgText {
class Text;
}

namespace ebba::widgets {

enum class CameraMode;

class OsgWidget : public QOpenGLWidget {
 public:
  explicit OsgWidget(QWidget* parent = nullptr);
  ~OsgWidget() override;

  void setSnapshot(std::shared_ptr<const sim::Snapshot> snapshot);
  void setOverlayText(const QString& text);
  void setCameraMode(CameraMode mode);
  CameraMode cameraMode() const { return camera_mode_; }
  int framesRendered() const { return frames_; }
  // Total time spent rendering frames in the GUI thread (s).
  double renderSeconds() const { return render_s_; }

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  void buildTerrain(const sim::Snapshot& s);
  void buildPath(const sim::Snapshot& s);
  void updateRobot(const sim::Snapshot& s);
  void updateContacts(const sim::Snapshot& s);
  void updateCamera(const sim::Snapshot& s);
  static int buttonOf(Qt::MouseButton b);

  osg::ref_ptr<osgViewer::Viewer> viewer_;
  osg::ref_ptr<osgViewer::GraphicsWindowEmbedded> window_;
  osg::ref_ptr<osgGA::OrbitManipulator> manipulator_;
  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Group> terrain_group_;
  osg::ref_ptr<osg::Group> robot_group_;
  osg::ref_ptr<osg::Group> path_group_;
  osg::ref_ptr<osg::Geode> contacts_geode_;
  osg::ref_ptr<osg::Camera> hud_;
  osg::ref_ptr<osgText::Text> overlay_;
  std::vector<osg::ref_ptr<osg::MatrixTransform>> robot_nodes_;
  MeshCache meshes_;  // URDF mesh visuals, loaded once per file
  std::shared_ptr<const sim::Snapshot> snapshot_;
  std::shared_ptr<const std::vector<sim::Shape>> terrain_built_;
  const void* path_built_ = nullptr;
  QString overlay_text_;
  CameraMode camera_mode_;
  bool camera_initialized_ = false;
  Eigen::Vector3d last_focus_ = Eigen::Vector3d::Zero();
  int frames_ = 0;
  double render_s_ = 0.0;
};

}  // namespace ebba::widgets
