#include "widgets/osg_window.h"

#include <QFileInfo>
#include <QMouseEvent>
#include <QOpenGLFramebufferObject>
#include <QTimer>
#include <QWheelEvent>
#include <QWidget>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <osg/BlendFunc>
#include <osg/Camera>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LineWidth>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/Point>
#include <osg/PolygonOffset>
#include <osg/ShapeDrawable>
#include <osg/TriangleIndexFunctor>
#include <osgGA/OrbitManipulator>
#include <osgText/Font>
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

// One drawable of `mode` primitives over all of `v`, coloured per vertex (or all in c[0] when c
// holds one colour), in a vertex buffer: the overlays are rebuilt whole, never edited.
osg::ref_ptr<osg::Geometry> batch(osg::Vec3Array* v, osg::Vec4Array* c, GLenum mode) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setUseDisplayList(false);
  g->setUseVertexBufferObjects(true);
  g->setVertexArray(v);
  g->setColorArray(c, c->size() == 1 ? osg::Array::BIND_OVERALL : osg::Array::BIND_PER_VERTEX);
  g->addPrimitiveSet(new osg::DrawArrays(mode, 0, static_cast<int>(v->size())));
  return g;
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

// Static terrain shapes (boxes, bricks, pallets, stones...) merged into one triangle batch per
// ground tile: a few hundred bricks become a few draw calls with one state, and the camera still
// culls the tiles it cannot see (each tile has its own bounding sphere).
constexpr double kTileSize = 3.0;  // m

struct TriangleCollector {
  std::vector<unsigned>* out = nullptr;
  unsigned offset = 0;
  void operator()(unsigned a, unsigned b, unsigned c) {
    out->push_back(offset + a);
    out->push_back(offset + b);
    out->push_back(offset + c);
  }
};

struct TerrainTile {
  osg::ref_ptr<osg::Vec3Array> vertices = new osg::Vec3Array;
  osg::ref_ptr<osg::Vec3Array> normals = new osg::Vec3Array;
  osg::ref_ptr<osg::Vec4Array> colours = new osg::Vec4Array;
  std::vector<unsigned> indices;
};

// Appends the tessellated shape, posed in the world, to the tile. False if it has no triangles.
bool appendShape(const sim::Shape& s, TerrainTile& tile) {
  osg::ref_ptr<osg::Drawable> d = makeDrawable(s);
  auto* g = dynamic_cast<osg::Geometry*>(d.get());
  if (!g) return false;
  auto* v = dynamic_cast<osg::Vec3Array*>(g->getVertexArray());
  auto* n = dynamic_cast<osg::Vec3Array*>(g->getNormalArray());
  if (!v || v->empty()) return false;
  const osg::Matrixd m = toMatrix(s.position, s.orientation);
  const osg::Quat rotation = m.getRotate();
  const bool per_vertex_normals = n && n->size() == v->size();
  const unsigned offset = static_cast<unsigned>(tile.vertices->size());
  const osg::Vec4 colour = toVec4(s.color);
  for (size_t i = 0; i < v->size(); ++i) {
    tile.vertices->push_back((*v)[i] * m);
    tile.normals->push_back(per_vertex_normals ? rotation * (*n)[i] : osg::Vec3(0, 0, 1));
    tile.colours->push_back(colour);
  }
  osg::TriangleIndexFunctor<TriangleCollector> collect;
  collect.out = &tile.indices;
  collect.offset = offset;
  g->accept(collect);
  return true;
}

osg::ref_ptr<osg::Geode> tileGeode(TerrainTile& tile) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setUseDisplayList(false);
  g->setUseVertexBufferObjects(true);
  g->setVertexArray(tile.vertices);
  g->setNormalArray(tile.normals, osg::Array::BIND_PER_VERTEX);
  g->setColorArray(tile.colours, osg::Array::BIND_PER_VERTEX);
  g->addPrimitiveSet(
      new osg::DrawElementsUInt(GL_TRIANGLES, tile.indices.begin(), tile.indices.end()));
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(g);
  return geode;
}

// The vector fonts tried for the overlay, in order (fonts-dejavu-core, then fonts found via
// OSG's own search path); OSG's built-in bitmap font is the last resort.
const char* const kFontCandidates[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/truetype/freefont/FreeSans.ttf",
    "DejaVuSans.ttf",
};

osg::ref_ptr<osgText::Font> loadOverlayFont(QString* file) {
  for (const char* f : kFontCandidates) {
    if (f[0] == '/' && !QFileInfo::exists(f)) continue;
    osg::ref_ptr<osgText::Font> font = osgText::readRefFontFile(f);
    if (font) {
      if (file) *file = f;
      return font;
    }
  }
  if (file) file->clear();
  return nullptr;
}

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

QString OsgWindow::overlayFontFile() {
  static const QString file = [] {
    QString f;
    loadOverlayFont(&f);
    return f;
  }();
  return file;
}

OsgWindow::OsgWindow()
    : QOpenGLWindow(QOpenGLWindow::NoPartialUpdate), camera_mode_(CameraMode::Follow) {
  setFlag(Qt::WindowDoesNotAcceptFocus);
}

QImage OsgWindow::renderImage() {
  if (!viewer_ || !context()) return QImage();
  makeCurrent();
  const qreal dpr = devicePixelRatio();
  const QSize px(std::max(1, static_cast<int>(width() * dpr)),
                 std::max(1, static_cast<int>(height() * dpr)));
  QOpenGLFramebufferObject fbo(px, QOpenGLFramebufferObject::CombinedDepthStencil);
  fbo.bind();
  // The frame goes into this FBO instead of the window's surface (and is not counted in the
  // frame statistics).
  window_->setDefaultFboId(fbo.handle());
  render_to_fbo_ = true;
  paintGL();
  render_to_fbo_ = false;
  QImage img = fbo.toImage();
  fbo.release();
  window_->setDefaultFboId(defaultFramebufferObject());
  doneCurrent();
  img.setDevicePixelRatio(dpr);
  return img;
}

OsgWindow::~OsgWindow() {
  // OSG releases GL objects on destruction: make the context current for it.
  if (viewer_) {
    makeCurrent();
    viewer_ = nullptr;
    doneCurrent();
  }
}

void OsgWindow::initializeGL() {
  const qreal dpr = devicePixelRatio();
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
  contacts_group_ = new osg::Group;
  root_->addChild(terrain_group_);
  root_->addChild(path_group_);
  root_->addChild(robot_group_);
  root_->addChild(contacts_group_);
  contacts_group_->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  // The sensed map and the rays: unlit, drawn in front of the terrain they lie on (the map's
  // squares sit 1 cm above their patch, and the polygon offset keeps them from flickering
  // through a surface at the same height).
  map_group_ = new osg::Group;
  rays_group_ = new osg::Group;
  map_group_->setNodeMask(0);
  rays_group_->setNodeMask(0);
  root_->addChild(map_group_);
  root_->addChild(rays_group_);
  map_group_->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  map_group_->getOrCreateStateSet()->setAttributeAndModes(new osg::PolygonOffset(-1.0f, -2.0f));
  rays_group_->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);

  // Contact markers: one shared sphere under pooled transforms; the support polygon and the COM
  // disc are single nodes updated in place.
  {
    osg::ref_ptr<osg::ShapeDrawable> sphere =
        new osg::ShapeDrawable(new osg::Sphere(osg::Vec3(), 0.012f));
    sphere->setColor(osg::Vec4(0.9f, 0.1f, 0.1f, 1.0f));
    contact_sphere_ = new osg::Geode;
    contact_sphere_->addDrawable(sphere);
    polygon_ = new osg::Geometry;
    polygon_->setDataVariance(osg::Object::DYNAMIC);
    polygon_->setUseDisplayList(false);
    polygon_->setUseVertexBufferObjects(true);
    polygon_vertices_ = new osg::Vec3Array;
    polygon_vertices_->reserve(32);
    polygon_->setVertexArray(polygon_vertices_);
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    c->push_back(osg::Vec4(0.1f, 0.75f, 0.2f, 1.0f));
    polygon_->setColorArray(c, osg::Array::BIND_OVERALL);
    polygon_draw_ = new osg::DrawArrays(GL_LINE_LOOP, 0, 0);
    polygon_->addPrimitiveSet(polygon_draw_);
    polygon_->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(2.5f));
    osg::ref_ptr<osg::Geode> polygon_geode = new osg::Geode;
    polygon_geode->addDrawable(polygon_);
    contacts_group_->addChild(polygon_geode);
    osg::ref_ptr<osg::ShapeDrawable> com =
        new osg::ShapeDrawable(new osg::Cylinder(osg::Vec3(), 0.025f, 0.004f));
    com->setColor(osg::Vec4(0.1f, 0.3f, 0.95f, 1.0f));
    osg::ref_ptr<osg::Geode> com_geode = new osg::Geode;
    com_geode->addDrawable(com);
    com_node_ = new osg::MatrixTransform;
    com_node_->setDataVariance(osg::Object::DYNAMIC);
    com_node_->addChild(com_geode);
    com_node_->setNodeMask(0);  // shown with the first snapshot
    contacts_group_->addChild(com_node_);
  }

  // Overlay: a HUD camera with the status lines top left (white on a translucent dark box, in
  // a vector font, wrapped to the view) and a badge top right (recording).
  hud_ = new osg::Camera;
  hud_->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
  hud_->setClearMask(GL_DEPTH_BUFFER_BIT);
  hud_->setRenderOrder(osg::Camera::POST_RENDER);
  hud_->setAllowEventFocus(false);
  hud_->setViewMatrix(osg::Matrix::identity());
  font_ = loadOverlayFont(nullptr);
  auto makeText = [this, dpr](const osg::Vec4& colour, osgText::Text::AlignmentType align) {
    osg::ref_ptr<osgText::Text> t = new osgText::Text;
    if (font_) t->setFont(font_);
    const float size = static_cast<float>(15 * dpr);
    t->setFontResolution(static_cast<unsigned>(std::lround(size * 2)),
                         static_cast<unsigned>(std::lround(size * 2)));
    t->setCharacterSize(size);
    t->setLineSpacing(0.2f);
    t->setColor(colour);
    t->setAlignment(align);
    t->setDrawMode(osgText::Text::TEXT | osgText::Text::FILLEDBOUNDINGBOX);
    t->setBoundingBoxColor(osg::Vec4(0.05f, 0.06f, 0.09f, 0.7f));
    t->setBoundingBoxMargin(static_cast<float>(5 * dpr));
    t->setDataVariance(osg::Object::DYNAMIC);
    return t;
  };
  overlay_ = makeText(osg::Vec4(1.0f, 1.0f, 1.0f, 1.0f), osgText::Text::LEFT_TOP);
  badge_ = makeText(osg::Vec4(1.0f, 0.35f, 0.3f, 1.0f), osgText::Text::RIGHT_TOP);
  osg::ref_ptr<osg::Geode> hudGeode = new osg::Geode;
  hudGeode->addDrawable(overlay_);
  hudGeode->addDrawable(badge_);
  osg::StateSet* hs = hudGeode->getOrCreateStateSet();
  hs->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  hs->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF);
  hs->setMode(GL_BLEND, osg::StateAttribute::ON);
  // Colour blends over the scene; the framebuffer's alpha stays 1. With alpha blended too, the
  // glyphs' soft edges left alpha below 1, and Qt, composing the view as premultiplied, showed
  // them as yellow and red fringes (the text looked like a bitmap font). OVERRIDE: osgText's
  // own blend function would blend alpha.
  hs->setAttributeAndModes(
      new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE),
      osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE);
  hs->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  hud_->addChild(hudGeode);
  root_->addChild(hud_);
  layoutHud(static_cast<int>(width() * dpr), static_cast<int>(height() * dpr));
  overlay_dirty_ = true;
  applyOverlay();

  viewer_->setSceneData(root_);
  manipulator_ = new osgGA::OrbitManipulator;
  manipulator_->setAllowThrow(false);
  viewer_->setCameraManipulator(manipulator_, false);
  viewer_->realize();
}

void OsgWindow::resizeGL(int w, int h) {
  if (!viewer_) return;
  const qreal dpr = devicePixelRatio();
  const int pw = static_cast<int>(w * dpr), ph = static_cast<int>(h * dpr);
  window_->resized(0, 0, pw, ph);
  window_->getEventQueue()->windowResize(0, 0, pw, ph);
  viewer_->getCamera()->setViewport(0, 0, pw, ph);
  viewer_->getCamera()->setProjectionMatrixAsPerspective(40.0, static_cast<double>(w) / h, 0.05,
                                                         200.0);
  layoutHud(pw, ph);
}

void OsgWindow::layoutHud(int pw, int ph) {
  const qreal dpr = devicePixelRatio();
  const float margin = static_cast<float>(10 * dpr);
  hud_->setProjectionMatrixAsOrtho2D(0, pw, 0, ph);
  overlay_->setPosition(osg::Vec3(margin, ph - margin, 0));
  hud_pw_ = pw;
  hud_ph_ = ph;
  // Wrap long lines inside the view (never clipped at the right edge).
  overlay_->setMaximumWidth(std::max(60.0f, pw - 2 * margin - 4 * margin));
  placeBadge();
}

void OsgWindow::placeBadge() {
  // Top right beside the status lines where both fit; in a narrow view the badge moves to the
  // bottom right, so that it never covers a status line (e.g. PAUSED).
  const qreal dpr = devicePixelRatio();
  const float margin = static_cast<float>(10 * dpr), box = badge_->getBoundingBoxMargin();
  auto width = [](const osgText::Text& t) {
    const osg::BoundingBox b = t.computeBoundingBox();
    return b.valid() ? b.xMax() - b.xMin() : 0.0f;
  };
  const float lines = overlay_text_.isEmpty() ? 0.0f : width(*overlay_) + 2 * box;
  const float badge = width(*badge_) + 2 * box;
  badge_beside_lines_ = margin + lines + margin + badge + margin <= hud_pw_;
  if (badge_beside_lines_) {
    badge_->setAlignment(osgText::Text::RIGHT_TOP);
    badge_->setPosition(osg::Vec3(hud_pw_ - margin, hud_ph_ - margin, 0));
  } else {
    badge_->setAlignment(osgText::Text::RIGHT_BOTTOM);
    badge_->setPosition(osg::Vec3(hud_pw_ - margin, margin, 0));
  }
}

void OsgWindow::applyOverlay() {
  if (!overlay_) return;
  overlay_->setText(overlay_text_.toStdString(), osgText::String::ENCODING_UTF8);
  overlay_->setNodeMask(overlay_text_.isEmpty() ? 0 : ~0u);
  badge_->setText(badge_text_.toStdString(), osgText::String::ENCODING_UTF8);
  badge_->setColor(badge_alert_ ? osg::Vec4(1.0f, 0.35f, 0.3f, 1.0f)
                                : osg::Vec4(0.85f, 0.85f, 0.85f, 1.0f));
  badge_->setNodeMask(badge_text_.isEmpty() ? 0 : ~0u);
  placeBadge();
  overlay_dirty_ = false;
  overlay_applied_s_ = nowSeconds();
}

void OsgWindow::setSnapshot(std::shared_ptr<const sim::Snapshot> snapshot) {
  snapshot_ = std::move(snapshot);
  update();
}

void OsgWindow::setOverlayText(const QString& text) {
  if (text == overlay_text_) return;
  overlay_text_ = text;
  overlayChanged();
}

void OsgWindow::setOverlayBadge(const QString& text, bool alert) {
  if (text == badge_text_ && alert == badge_alert_) return;
  badge_text_ = text;
  badge_alert_ = alert;
  overlayChanged();
}

void OsgWindow::overlayChanged() {
  overlay_dirty_ = true;
  update();
  // Throttled in paintGL: make sure a last change is drawn even if nothing else repaints.
  if (!overlay_repaint_pending_) {
    overlay_repaint_pending_ = true;
    QTimer::singleShot(120, this, [this] {
      overlay_repaint_pending_ = false;
      if (overlay_dirty_) update();
    });
  }
}

void OsgWindow::setCameraMode(CameraMode mode) {
  camera_mode_ = mode;
  camera_initialized_ = false;
  update();
}

void OsgWindow::setShowMap(bool on) {
  show_map_ = on;
  update();
}

void OsgWindow::setShowRays(bool on) {
  show_rays_ = on;
  update();
}

void OsgWindow::buildMap(const sim::MapOverlay& m) {
  // One square per patch, 90 % of the cell (the gaps show where cells meet), coloured by
  // height; one batch for the whole map.
  map_group_->removeChildren(0, map_group_->getNumChildren());
  map_patches_ = m.patches.size();
  if (m.patches.empty()) return;
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
  v->reserve(4 * m.patches.size());
  c->reserve(4 * m.patches.size());
  const float h = static_cast<float>(0.45 * m.cell);
  for (const Eigen::Vector3f& p : m.patches) {
    const float z = p.z() + 0.01f;
    v->push_back(osg::Vec3(p.x() - h, p.y() - h, z));
    v->push_back(osg::Vec3(p.x() + h, p.y() - h, z));
    v->push_back(osg::Vec3(p.x() + h, p.y() + h, z));
    v->push_back(osg::Vec3(p.x() - h, p.y() + h, z));
    const osg::Vec4 colour = toVec4(mapHeightColour(p.z(), m.z_min, m.z_max));
    for (int k = 0; k < 4; ++k) c->push_back(colour);
  }
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(batch(v, c, GL_QUADS));
  map_group_->addChild(geode);
}

void OsgWindow::buildRays(const sim::RayOverlay& r) {
  // A line from the sensor to each point: returns orange, rays without return faint blue-grey
  // (they end at max range); the returns themselves as dots.
  rays_group_->removeChildren(0, rays_group_->getNumChildren());
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
  osg::ref_ptr<osg::Vec3Array> pv = new osg::Vec3Array;
  // Translucent: a laser's few hundred rays read as a fan, not as a solid sheet.
  const osg::Vec4 hit(1.0f, 0.45f, 0.05f, 0.3f), miss(0.55f, 0.6f, 0.7f, 0.15f);
  rays_ = 0;
  for (const sim::RayOverlay::Scan& scan : r.scans) {
    const osg::Vec3 o(scan.origin.x(), scan.origin.y(), scan.origin.z());
    for (size_t i = 0; i < scan.ends.size(); ++i) {
      const Eigen::Vector3f& e = scan.ends[i];
      const bool h = i < scan.hit.size() && scan.hit[i];
      v->push_back(o);
      v->push_back(osg::Vec3(e.x(), e.y(), e.z()));
      c->push_back(h ? hit : miss);
      c->push_back(h ? hit : miss);
      if (h) pv->push_back(osg::Vec3(e.x(), e.y(), e.z()));
    }
    rays_ += scan.ends.size();
  }
  if (v->empty()) return;
  osg::ref_ptr<osg::Geometry> lines = batch(v, c, GL_LINES);
  osg::StateSet* ls = lines->getOrCreateStateSet();
  ls->setMode(GL_BLEND, osg::StateAttribute::ON);
  ls->setAttributeAndModes(
      new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE));
  ls->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(lines);
  if (!pv->empty()) {
    osg::ref_ptr<osg::Vec4Array> dc = new osg::Vec4Array;
    dc->push_back(osg::Vec4(0.9f, 0.1f, 0.1f, 1.0f));
    osg::ref_ptr<osg::Geometry> dots = batch(pv, dc, GL_POINTS);
    dots->getOrCreateStateSet()->setAttributeAndModes(new osg::Point(4.0f));
    geode->addDrawable(dots);
  }
  rays_group_->addChild(geode);
}

void OsgWindow::buildTerrain(const sim::Snapshot& s) {
  terrain_group_->removeChildren(0, terrain_group_->getNumChildren());
  terrain_batches_ = 0;
  std::map<std::pair<int, int>, TerrainTile> tiles;
  for (const sim::Shape& shape : *s.terrain) {
    const bool own_node =
        shape.kind == sim::ShapeKind::Plane || shape.kind == sim::ShapeKind::HeightField;
    if (!own_node) {
      const std::pair<int, int> key(static_cast<int>(std::floor(shape.position.x() / kTileSize)),
                                    static_cast<int>(std::floor(shape.position.y() / kTileSize)));
      if (appendShape(shape, tiles[key])) continue;
    }
    ++terrain_batches_;
    osg::ref_ptr<osg::MatrixTransform> t = new osg::MatrixTransform;
    t->setMatrix(toMatrix(shape.position, shape.orientation));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(makeDrawable(shape));
    t->addChild(geode);
    if (shape.kind == sim::ShapeKind::Plane) t->addChild(makeGroundGrid(shape));
    terrain_group_->addChild(t);
  }
  for (auto& [key, tile] : tiles) {
    if (tile.indices.empty()) continue;
    terrain_group_->addChild(tileGeode(tile));
    ++terrain_batches_;
  }
  terrain_built_ = s.terrain;
}

void OsgWindow::buildPath(const sim::Snapshot& s) {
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

void OsgWindow::updateRobot(const sim::Snapshot& s) {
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

void OsgWindow::updateContacts(const sim::Snapshot& s) {
  // Red dots at the foot contacts: pooled transforms over one sphere, grown only when more
  // contacts than ever before are shown.
  const size_t n = s.contact_points.size();
  while (contact_nodes_.size() < n) {
    osg::ref_ptr<osg::MatrixTransform> t = new osg::MatrixTransform;
    t->setDataVariance(osg::Object::DYNAMIC);
    t->addChild(contact_sphere_);
    contacts_group_->addChild(t);
    contact_nodes_.push_back(t);
  }
  for (size_t i = 0; i < contact_nodes_.size(); ++i) {
    if (i < n) {
      const auto& p = s.contact_points[i];
      contact_nodes_[i]->setMatrix(osg::Matrixd::translate(p.x(), p.y(), p.z()));
      contact_nodes_[i]->setNodeMask(~0u);
    } else {
      contact_nodes_[i]->setNodeMask(0);
    }
  }
  // Support polygon (green outline) and the projected centre of mass (blue disc): the static
  // stability at a glance (the COM inside the polygon). Updated in place.
  const size_t m = s.support_polygon.size() >= 2 ? s.support_polygon.size() : 0;
  polygon_vertices_->resize(m);
  for (size_t i = 0; i < m; ++i) {
    const auto& p = s.support_polygon[i];
    (*polygon_vertices_)[i].set(p.x(), p.y(), p.z());
  }
  polygon_draw_->setCount(static_cast<GLsizei>(m));
  polygon_vertices_->dirty();
  polygon_->dirtyBound();
  com_node_->setNodeMask(~0u);
  com_node_->setMatrix(
      osg::Matrixd::translate(s.com_ground.x(), s.com_ground.y(), s.com_ground.z()));
}

void OsgWindow::updateCamera(const sim::Snapshot& s) {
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

void OsgWindow::paintGL() {
  if (!viewer_) return;
  const auto t0 = std::chrono::steady_clock::now();
  // OSG draws into the window's surface, or the FBO of renderImage().
  if (!render_to_fbo_) window_->setDefaultFboId(defaultFramebufferObject());
  if (snapshot_) {
    const sim::Snapshot& s = *snapshot_;
    if (s.terrain && s.terrain != terrain_built_) buildTerrain(s);
    if (s.path.get() != path_built_) buildPath(s);
    updateRobot(s);
    updateContacts(s);
    updateCamera(s);
    // The perception overlays are rebuilt only when shown and changed (the station shares one
    // overlay between snapshots until it has a new one).
    if (show_map_ && s.map && s.map != map_built_) {
      buildMap(*s.map);
      map_built_ = s.map;
    }
    if (show_rays_ && s.rays && s.rays != rays_built_) {
      buildRays(*s.rays);
      rays_built_ = s.rays;
    }
    map_group_->setNodeMask(show_map_ && s.map ? ~0u : 0u);
    rays_group_->setNodeMask(show_rays_ && s.rays ? ~0u : 0u);
    if (!s.map) map_patches_ = 0;
    if (!s.rays) rays_ = 0;
  }
  if (overlay_dirty_ && nowSeconds() - overlay_applied_s_ >= 0.1) applyOverlay();
  viewer_->frame();
  if (render_to_fbo_) return;
  ++frames_;
  const auto t1 = std::chrono::steady_clock::now();
  render_s_ += std::chrono::duration<double>(t1 - t0).count();
  const double now = std::chrono::duration<double>(t1.time_since_epoch()).count();
  if (last_frame_end_s_ > 0.0) {
    frame_ms_[frame_ms_count_ % kFrameHistory] =
        static_cast<float>(1000.0 * (now - last_frame_end_s_));
    ++frame_ms_count_;
  }
  last_frame_end_s_ = now;
  if (fps_since_s_ <= 0.0) fps_since_s_ = now;
  ++fps_frames_;
  if (now - fps_since_s_ >= 1.0) {
    fps_ = fps_frames_ / (now - fps_since_s_);
    fps_frames_ = 0;
    fps_since_s_ = now;
  }
}

std::vector<double> OsgWindow::frameIntervalsMs() const {
  const size_t n = std::min(frame_ms_count_, kFrameHistory);
  std::vector<double> out;
  out.reserve(n);
  for (size_t i = frame_ms_count_ - n; i < frame_ms_count_; ++i) {
    out.push_back(frame_ms_[i % kFrameHistory]);
  }
  return out;
}

int OsgWindow::buttonOf(Qt::MouseButton b) {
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

void OsgWindow::mousePressEvent(QMouseEvent* e) {
  if (focus_target_) focus_target_->setFocus(Qt::MouseFocusReason);
  if (!window_) return;
  const qreal dpr = devicePixelRatio();
  window_->getEventQueue()->mouseButtonPress(e->x() * dpr, e->y() * dpr, buttonOf(e->button()));
  update();
}

void OsgWindow::mouseReleaseEvent(QMouseEvent* e) {
  if (!window_) return;
  const qreal dpr = devicePixelRatio();
  window_->getEventQueue()->mouseButtonRelease(e->x() * dpr, e->y() * dpr, buttonOf(e->button()));
  update();
}

void OsgWindow::mouseMoveEvent(QMouseEvent* e) {
  if (!window_) return;
  const qreal dpr = devicePixelRatio();
  window_->getEventQueue()->mouseMotion(e->x() * dpr, e->y() * dpr);
  update();
}

void OsgWindow::wheelEvent(QWheelEvent* e) {
  if (!window_) return;
  window_->getEventQueue()->mouseScroll(e->angleDelta().y() > 0
                                            ? osgGA::GUIEventAdapter::SCROLL_UP
                                            : osgGA::GUIEventAdapter::SCROLL_DOWN);
  update();
}

}  // namespace ebba::widgets
