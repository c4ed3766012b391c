// OsgWindow: OpenSceneGraph in a QOpenGLWindow (single-threaded embedded viewer, scene made
// after initializeGL, devicePixelRatio honoured), shown inside the station through a window
// container. A native GL window draws straight into its own surface: with a QOpenGLWidget, Qt
// composes the whole top-level window through OpenGL on every frame (the widgets' backing
// store uploaded and blended over the view's texture), which under software GL cost more than
// drawing the scene (README: The station under Xvfb). It turns snapshots into an OSG scene: the
// static terrain once (merged per ground tile, so the camera culls tiles and draws few
// batches), the robot's shapes as transforms updated per frame, path and contacts from pooled
// nodes (no allocation per frame), and a HUD overlay in a vector font.
//
// The window never takes the keyboard focus (the station's drive keys, shortcuts and focus
// frame live in the widget world): a click gives the focus to its focus target instead.
#pragma once

#include <QOpenGLWindow>
#include <QPointer>
#include <QStringList>
#include <array>
#include <memory>
#include <osg/Array>
#include <osg/ref_ptr>
#include <vector>

#include "sim/snapshot.h"
#include "widgets/mesh_cache.h"

namespace osg {
class DrawArrays;
class Geometry;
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
class Font;
class Text;
}  // namespace osgText

namespace ebba::widgets {

enum class CameraMode;

class OsgWindow : public QOpenGLWindow {
 public:
  OsgWindow();
  ~OsgWindow() override;

  // The widget that takes the keyboard focus when the view is clicked (the scene view).
  void setFocusTarget(QWidget* target) { focus_target_ = target; }
  // The current scene rendered into an image of the window's size (device pixels), whether or
  // not the window is exposed; a null image before the GL context exists.
  QImage renderImage();

  void setSnapshot(std::shared_ptr<const sim::Snapshot> snapshot);
  // The overlay's lines (top left, on a dark box, wrapped to the view's width) and a badge (top
  // right, e.g. the recording dot); applied at most every 100 ms, so that a clock in the text
  // does not re-layout the glyphs every frame.
  void setOverlayText(const QString& text);
  void setOverlayBadge(const QString& text, bool alert);
  // Frames per second over the last second (0 before the first second).
  double measuredFps() const { return fps_; }
  // The font file the overlay uses (empty: OSG's built-in bitmap font, no TrueType found).
  static QString overlayFontFile();
  // Terrain drawables after merging (for tests and statistics).
  int terrainBatches() const { return terrain_batches_; }
  // Whether the badge sits top right beside the status lines (false: bottom right, the view
  // being too narrow for both).
  bool badgeBesideLines() const { return badge_beside_lines_; }
  void setCameraMode(CameraMode mode);
  CameraMode cameraMode() const { return camera_mode_; }
  // The snapshot's sensed surface map (squares coloured by height) and sensor rays; both off
  // until asked for. Drawn only when the snapshot carries them (sensed perception).
  void setShowMap(bool on);
  void setShowRays(bool on);
  bool showMap() const { return show_map_; }
  bool showRays() const { return show_rays_; }
  // What the last frame drew of them (0 when hidden or absent).
  size_t mapPatchesDrawn() const { return show_map_ ? map_patches_ : 0; }
  size_t raysDrawn() const { return show_rays_ ? rays_ : 0; }
  int framesRendered() const { return frames_; }
  // Total time spent rendering frames in the GUI thread (s).
  double renderSeconds() const { return render_s_; }
  // The intervals between the last frames (ms, oldest first, at most kFrameHistory): what the
  // operator sees as frame time, rendering and everything else of the GUI thread included.
  static constexpr size_t kFrameHistory = 8192;
  std::vector<double> frameIntervalsMs() const;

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
  void buildMap(const sim::MapOverlay& m);
  void buildRays(const sim::RayOverlay& r);
  void applyOverlay();
  void overlayChanged();
  void layoutHud(int pw, int ph);
  void placeBadge();
  static int buttonOf(Qt::MouseButton b);

  QPointer<QWidget> focus_target_;
  osg::ref_ptr<osgViewer::Viewer> viewer_;
  osg::ref_ptr<osgViewer::GraphicsWindowEmbedded> window_;
  osg::ref_ptr<osgGA::OrbitManipulator> manipulator_;
  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Group> terrain_group_;
  osg::ref_ptr<osg::Group> robot_group_;
  osg::ref_ptr<osg::Group> path_group_;
  osg::ref_ptr<osg::Group> contacts_group_;
  osg::ref_ptr<osg::Group> map_group_;
  osg::ref_ptr<osg::Group> rays_group_;
  // The overlays drawn (held, so that a new one never has the address of the one drawn).
  std::shared_ptr<const sim::MapOverlay> map_built_;
  std::shared_ptr<const sim::RayOverlay> rays_built_;
  size_t map_patches_ = 0, rays_ = 0;
  bool show_map_ = false, show_rays_ = false;
  // Pooled contact markers (one shared sphere), the support polygon and the COM disc.
  osg::ref_ptr<osg::Geode> contact_sphere_;
  std::vector<osg::ref_ptr<osg::MatrixTransform>> contact_nodes_;
  osg::ref_ptr<osg::Geometry> polygon_;
  osg::ref_ptr<osg::Vec3Array> polygon_vertices_;
  osg::ref_ptr<osg::DrawArrays> polygon_draw_;
  osg::ref_ptr<osg::MatrixTransform> com_node_;
  osg::ref_ptr<osg::Camera> hud_;
  osg::ref_ptr<osgText::Font> font_;
  osg::ref_ptr<osgText::Text> overlay_;
  osg::ref_ptr<osgText::Text> badge_;
  QString badge_text_;
  bool badge_alert_ = false;
  int hud_pw_ = 0, hud_ph_ = 0;  // the HUD's size in pixels
  bool badge_beside_lines_ = true;
  bool overlay_dirty_ = false;
  bool overlay_repaint_pending_ = false;
  double overlay_applied_s_ = -1.0;
  int terrain_batches_ = 0;
  double fps_ = 0.0;
  int fps_frames_ = 0;
  double fps_since_s_ = 0.0;
  std::vector<osg::ref_ptr<osg::MatrixTransform>> robot_nodes_;
  MeshCache meshes_;  // URDF mesh visuals, loaded once per file
  std::shared_ptr<const sim::Snapshot> snapshot_;
  std::shared_ptr<const std::vector<sim::Shape>> terrain_built_;
  const void* path_built_ = nullptr;
  QString overlay_text_;
  CameraMode camera_mode_;
  bool camera_initialized_ = false;
  Eigen::Vector3d last_focus_ = Eigen::Vector3d::Zero();
  bool render_to_fbo_ = false;  // renderImage() is drawing
  int frames_ = 0;
  double render_s_ = 0.0;
  std::array<float, kFrameHistory> frame_ms_{};  // a ring: no allocation per frame
  size_t frame_ms_count_ = 0;                    // intervals recorded in all
  double last_frame_end_s_ = 0.0;
};

}  // namespace ebba::widgets
