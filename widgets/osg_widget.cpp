#include "widgets/osg_widget.h"

#include <QMouseEvent>
#include <QWheelEvent>
#include <chrono>
#include <cmath>
#include <osg/Camera>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LineWidth>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/PolygonOffset>
#include <osg/ShapeDrawable>
#include <osgGA/OrbitManipulator>
#include <osgText/Text>
#include <osgViewer/Viewer>

#include "widgets/scene_view.h"

namespace ebba::widgets {

namespace {

osg::Vec4 toVec4(const sim::Color& c) {
  return {c.r, c.g, c.b, c.a};
}

osg::Matrixd toMatrix(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  osg::Matrixd m;
  m.makeRotate(osg::Quat(q.x(), q.y(), q.z(), q.w()));
  m.postMultTranslate(osg::Vec3d(p.x(), p.y(), p.z()));
  return m;
}

// A drawable for one shape in its own frame (the transform above it carries the pose).
osg::ref_ptr<osg::Drawable> makeDrawable(const sim::Shape& s) {
  osg::ref_ptr<osg::Shape> shape;
  switch (s.kind) {
    case sim::ShapeKind::Box:
      shape = new osg::Box(osg::Vec3(), s.size.x(), s.size.y(), s.size.z());
      break;
    case sim::ShapeKind::Sphere:
      shape = new osg::Sphere(osg::Vec3(), s.size.x());
      break;
    case sim::ShapeKind::Cylinder:
      shape = new osg::Cylinder(osg::Vec3(), s.size.x(), s.size.y());
      break;
    case sim::ShapeKind::Capsule:
      shape = new osg::Capsule(osg::Vec3(), s.size.x(), s.size.y());
      break;
    case sim::ShapeKind::Plane:
      shape = new osg::Box(osg::Vec3(0, 0, -0.01f), s.size.x(), s.size.y(), 0.02f);
      break;
    case sim::ShapeKind::Mesh:  // drawn by MeshCache, never here
      shape = new osg::Box(osg::Vec3(), 0.0f);
      break;
    case sim::ShapeKind::HeightField: {
      const sim::HeightFieldData& d = *s.heightfield;
      osg::ref_ptr<osg::HeightField> hf = new osg::HeightField;
      hf->allocate(d.nx, d.ny);
      hf->setOrigin(osg::Vec3(-0.5f * (d.nx - 1) * d.dx, -0.5f * (d.ny - 1) * d.dy, 0.0f));
      hf->setXInterval(d.dx);
      hf->setYInterval(d.dy);
      for (int iy = 0; iy < d.ny; ++iy) {
        for (int ix = 0; ix < d.nx; ++ix) hf->setHeight(ix, iy, d.height(ix, iy));
      }
      shape = hf;
      break;
    }
  }
  osg::ref_ptr<osg::TessellationHints> hints = new osg::TessellationHints;
  hints->setDetailRatio(0.6f);
  osg::ref_ptr<osg::ShapeDrawable> d = new osg::ShapeDrawable(shape, hints);
  d->setColor(toVec4(s.color));
  return d;
}

// Grid lines on the ground every metre, so motion is visible on plain ground.
osg::ref_ptr<osg::Geode> makeGroundGrid(const sim::Shape& plane) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  const double hx = 0.5 * plane.size.x(), hy = 0.5 * plane.size.y();
  const double cx = plane.position.x(), cy = plane.position.y();
  for (double x = std::ceil(cx - hx); x <= cx + hx; x += 1.0) {
    v->push_back(osg::Vec3(x, cy - hy, 0.002f));
    v->push_back(osg::Vec3(x, cy + hy, 0.002f));
  }
  for (double y = std::ceil(cy - hy); y <= cy + hy; y += 1.0) {
    v->push_back(osg::Vec3(cx - hx, y, 0.002f));
    v->push_back(osg::Vec3(cx + hx, y, 0.002f));
  }
  g->setVertexArray(v);
  osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
  c->push_back(osg::Vec4(0.35f, 0.38f, 0.40f, 1.0f));
  g->setColorArray(c, osg::Array::BIND_OVERALL);
  g->addPrimitiveSet(new osg::DrawArrays(GL_LINES, 0, static_cast<int>(v->size())));
  g->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(g);
  return geode;
}

}  // namespace

OsgWidget::OsgWidget(QWidget* parent) : QOpenGLWidget(parent), camera_mode_(CameraMode::Follow) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
}

OsgWidget::~OsgWidget() {
  // OSG releases GL objects on destruction: make the context current for it.
  if (viewer_) {
    makeCurrent();
    viewer_ = nullptr;
    doneCurrent();
  }
}

void OsgWidget::initializeGL() {
  const qreal dpr = devicePixelRatioF();
  window_ = new osgViewer::GraphicsWindowEmbedded(0, 0, static_cast<int>(width() * dpr),
                                                  static_cast<int>(height() * dpr));
  viewer_ = new osgViewer::Viewer;
  viewer_->setThreadingModel(osgViewer::Viewer::SingleThreaded);
  osg::Camera* cam = viewer_->getCamera();
  cam->setGraphicsContext(window_);
  cam->setViewport(0, 0, static_cast<int>(width() * dpr), static_cast<int>(height() * dpr));
  cam->setProjectionMatrixAsPerspective(40.0, static_cast<double>(width()) / height(), 0.05, 200.0);
  cam->setClearColor(osg::Vec4(0.78f, 0.84f, 0.90f, 1.0f));

  root_ = new osg::Group;
  terrain_group_ = new osg::Group;
  robot_group_ = new osg::Group;
  path_group_ = new osg::Group;
  contacts_geode_ = new osg::Geode;
  root_->addChild(terrain_group_);
  root_->addChild(path_group_);
  root_->addChild(robot_group_);
  root_->addChild(contacts_geode_);
  contacts_geode_->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);

  // Overlay: a HUD camera with one text line in the top-left corner.
  hud_ = new osg::Camera;
  hud_->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
  hud_->setClearMask(GL_DEPTH_BUFFER_BIT);
  hud_->setRenderOrder(osg::Camera::POST_RENDER);
  hud_->setAllowEventFocus(false);
  hud_->setProjectionMatrixAsOrtho2D(0, width() * dpr, 0, height() * dpr);
  hud_->setViewMatrix(osg::Matrix::identity());
  overlay_ = new osgText::Text;
  overlay_->setCharacterSize(static_cast<float>(15 * dpr));
  overlay_->setColor(osg::Vec4(1.0f, 1.0f, 1.0f, 1.0f));
  overlay_->setBackdropType(osgText::Text::OUTLINE);
  overlay_->setBackdropColor(osg::Vec4(0.05f, 0.05f, 0.08f, 1.0f));
  overlay_->setDataVariance(osg::Object::DYNAMIC);
  overlay_->setPosition(osg::Vec3(10 * dpr, (height() - 22) * dpr, 0));
  overlay_->setText(overlay_text_.toStdString());
  osg::ref_ptr<osg::Geode> hudGeode = new osg::Geode;
  hudGeode->addDrawable(overlay_);
  hudGeode->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  hud_->addChild(hudGeode);
  root_->addChild(hud_);

  viewer_->setSceneData(root_);
  manipulator_ = new osgGA::OrbitManipulator;
  manipulator_->setAllowThrow(false);
  viewer_->setCameraManipulator(manipulator_, false);
  viewer_->realize();
}

void OsgWidget::resizeGL(int w, int h) {
  if (!viewer_) return;
  const qreal dpr = devicePixelRatioF();
  const int pw = static_cast<int>(w * dpr), ph = static_cast<int>(h * dpr);
  window_->resized(0, 0, pw, ph);
  window_->getEventQueue()->windowResize(0, 0, pw, ph);
  viewer_->getCamera()->setViewport(0, 0, pw, ph);
  viewer_->getCamera()->setProjectionMatrixAsPerspective(40.0, static_cast<double>(w) / h, 0.05,
                                                         200.0);
  hud_->setProjectionMatrixAsOrtho2D(0, pw, 0, ph);
  overlay_->setPosition(osg::Vec3(10 * dpr, ph - 22 * dpr, 0));
}

void OsgWidget::setSnapshot(std::shared_ptr<const sim::Snapshot> snapshot) {
  snapshot_ = std::move(snapshot);
  update();
}

void OsgWidget::setOverlayText(const QString& text) {
  overlay_text_ = text;
  if (overlay_) overlay_->setText(text.toStdString());
  update();
}

void OsgWidget::setCameraMode(CameraMode mode) {
  camera_mode_ = mode;
  camera_initialized_ = false;
  update();
}

void OsgWidget::buildTerrain(const sim::Snapshot& s) {
  terrain_group_->removeChildren(0, terrain_group_->getNumChildren());
  for (const sim::Shape& shape : *s.terrain) {
    osg::ref_ptr<osg::MatrixTransform> t = new osg::MatrixTransform;
    t->setMatrix(toMatrix(shape.position, shape.orientation));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(makeDrawable(shape));
    t->addChild(geode);
    if (shape.kind == sim::ShapeKind::Plane) t->addChild(makeGroundGrid(shape));
    terrain_group_->addChild(t);
  }
  terrain_built_ = s.terrain;
}

void OsgWidget::buildPath(const sim::Snapshot& s) {
  path_group_->removeChildren(0, path_group_->getNumChildren());
  path_built_ = s.path.get();
  if (!s.path || s.path->size() < 2) return;
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  for (const auto& p : *s.path) v->push_back(osg::Vec3(p.x(), p.y(), p.z() + 0.01));
  g->setVertexArray(v);
  osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
  c->push_back(osg::Vec4(0.95f, 0.55f, 0.05f, 1.0f));
  g->setColorArray(c, osg::Array::BIND_OVERALL);
  g->addPrimitiveSet(new osg::DrawArrays(GL_LINE_STRIP, 0, static_cast<int>(v->size())));
  osg::StateSet* ss = g->getOrCreateStateSet();
  ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  ss->setAttributeAndModes(new osg::LineWidth(3.0f));
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(g);
  path_group_->addChild(geode);
}

void OsgWidget::updateRobot(const sim::Snapshot& s) {
  if (robot_nodes_.size() != s.robot.size()) {
    robot_group_->removeChildren(0, robot_group_->getNumChildren());
    robot_nodes_.clear();
    for (const sim::Shape& shape : s.robot) {
      osg::ref_ptr<osg::MatrixTransform> t = new osg::MatrixTransform;
      t->setDataVariance(osg::Object::DYNAMIC);
      if (shape.kind == sim::ShapeKind::Mesh) {
        t->addChild(meshes_.node(shape));
      } else {
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(makeDrawable(shape));
        t->addChild(geode);
      }
      robot_group_->addChild(t);
      robot_nodes_.push_back(t);
    }
  }
  for (size_t i = 0; i < s.robot.size(); ++i) {
    robot_nodes_[i]->setMatrix(toMatrix(s.robot[i].position, s.robot[i].orientation));
  }
}

void OsgWidget::updateContacts(const sim::Snapshot& s) {
  contacts_geode_->removeDrawables(0, contacts_geode_->getNumDrawables());
  for (const auto& p : s.contact_points) {
    osg::ref_ptr<osg::ShapeDrawable> d =
        new osg::ShapeDrawable(new osg::Sphere(osg::Vec3(p.x(), p.y(), p.z()), 0.012f));
    d->setColor(osg::Vec4(0.9f, 0.1f, 0.1f, 1.0f));
    contacts_geode_->addDrawable(d);
  }
  // Support polygon (green outline) and the projected centre of mass (blue disc): the static
  // stability at a glance (the COM inside the polygon).
  if (s.support_polygon.size() >= 2) {
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (const auto& p : s.support_polygon) v->push_back(osg::Vec3(p.x(), p.y(), p.z()));
    g->setVertexArray(v);
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    c->push_back(osg::Vec4(0.1f, 0.75f, 0.2f, 1.0f));
    g->setColorArray(c, osg::Array::BIND_OVERALL);
    g->addPrimitiveSet(new osg::DrawArrays(GL_LINE_LOOP, 0, static_cast<int>(v->size())));
    g->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(2.5f));
    contacts_geode_->addDrawable(g);
  }
  osg::ref_ptr<osg::ShapeDrawable> com = new osg::ShapeDrawable(new osg::Cylinder(
      osg::Vec3(s.com_ground.x(), s.com_ground.y(), s.com_ground.z()), 0.025f, 0.004f));
  com->setColor(osg::Vec4(0.1f, 0.3f, 0.95f, 1.0f));
  contacts_geode_->addDrawable(com);
}

void OsgWidget::updateCamera(const sim::Snapshot& s) {
  const osg::Vec3d focus(s.base_position.x(), s.base_position.y(), s.base_position.z());
  if (!camera_initialized_) {
    const double yaw = camera_mode_ == CameraMode::Top ? 0.0 : s.base_yaw;
    osg::Vec3d eye;
    if (camera_mode_ == CameraMode::Top) {
      eye = focus + osg::Vec3d(0, -0.01, 6.0);
    } else {
      // Behind and to the left of the robot, looking down about 30 degrees.
      const double a = yaw + M_PI + 0.6;
      eye = focus + osg::Vec3d(2.2 * std::cos(a), 2.2 * std::sin(a), 1.4);
    }
    manipulator_->setTransformation(eye, focus, osg::Vec3d(0, 0, 1));
    camera_initialized_ = true;
  } else if (camera_mode_ != CameraMode::Orbit) {
    // Follow and top view keep the robot in the centre; orbit leaves the camera to the user.
    manipulator_->setCenter(focus);
  }
}

void OsgWidget::paintGL() {
  if (!viewer_) return;
  const auto t0 = std::chrono::steady_clock::now();
  // Qt renders this widget into its own framebuffer object; OSG must draw into that one.
  window_->setDefaultFboId(defaultFramebufferObject());
  if (snapshot_) {
    const sim::Snapshot& s = *snapshot_;
    if (s.terrain && s.terrain != terrain_built_) buildTerrain(s);
    if (s.path.get() != path_built_) buildPath(s);
    updateRobot(s);
    updateContacts(s);
    updateCamera(s);
  }
  viewer_->frame();
  ++frames_;
  render_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int OsgWidget::buttonOf(Qt::MouseButton b) {
  switch (b) {
    case Qt::LeftButton:
      return 1;
    case Qt::MiddleButton:
      return 2;
    case Qt::RightButton:
      return 3;
    default:
      return 0;
  }
}

void OsgWidget::mousePressEvent(QMouseEvent* e) {
  if (!window_) return;
  const qreal dpr = devicePixelRatioF();
  window_->getEventQueue()->mouseButtonPress(e->x() * dpr, e->y() * dpr, buttonOf(e->button()));
  update();
}

void OsgWidget::mouseReleaseEvent(QMouseEvent* e) {
  if (!window_) return;
  const qreal dpr = devicePixelRatioF();
  window_->getEventQueue()->mouseButtonRelease(e->x() * dpr, e->y() * dpr, buttonOf(e->button()));
  update();
}

void OsgWidget::mouseMoveEvent(QMouseEvent* e) {
  if (!window_) return;
  const qreal dpr = devicePixelRatioF();
  window_->getEventQueue()->mouseMotion(e->x() * dpr, e->y() * dpr);
  update();
}

void OsgWidget::wheelEvent(QWheelEvent* e) {
  if (!window_) return;
  window_->getEventQueue()->mouseScroll(e->angleDelta().y() > 0
                                            ? osgGA::GUIEventAdapter::SCROLL_UP
                                            : osgGA::GUIEventAdapter::SCROLL_DOWN);
  update();
}

}  // namespace ebba::widgets
