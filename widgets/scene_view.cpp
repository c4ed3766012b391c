#include "widgets/scene_view.h"

#include <QLabel>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QPainter>
#include <QVBoxLayout>
#include <algorithm>

#include "widgets/osg_window.h"

namespace ebba::widgets {

sim::Color mapHeightColour(float z, float z_min, float z_max) {
  const float span = z_max - z_min;
  float t = span > 1e-6f ? (z - z_min) / span : 0.5f;
  t = std::clamp(std::isfinite(t) ? t : 0.5f, 0.0f, 1.0f);
  // Piecewise linear through blue, cyan, green, yellow, red.
  static const float stops[5][3] = {{0.15f, 0.25f, 0.95f},
                                    {0.1f, 0.8f, 0.9f},
                                    {0.2f, 0.8f, 0.2f},
                                    {0.95f, 0.85f, 0.1f},
                                    {0.95f, 0.12f, 0.08f}};
  const float f = t * 4.0f;
  const int i = std::min(3, static_cast<int>(f));
  const float u = f - static_cast<float>(i);
  sim::Color c;
  c.r = stops[i][0] + u * (stops[i + 1][0] - stops[i][0]);
  c.g = stops[i][1] + u * (stops[i + 1][1] - stops[i][1]);
  c.b = stops[i][2] + u * (stops[i + 1][2] - stops[i][2]);
  c.a = 1.0f;
  return c;
}

bool SceneView::openGlAvailable(QString* why) {
  QOpenGLContext ctx;
  if (!ctx.create()) {
    if (why) *why = "no OpenGL context could be created";
    return false;
  }
  QOffscreenSurface surface;
  surface.setFormat(ctx.format());
  surface.create();
  if (!surface.isValid() || !ctx.makeCurrent(&surface)) {
    if (why) *why = "the OpenGL context cannot be made current";
    return false;
  }
  ctx.doneCurrent();
  return true;
}

SceneView::SceneView(QWidget* parent, bool gl) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  QString why = "disabled (EBBA_NO_GL)";
  if (gl && openGlAvailable(&why)) {
    // The GL window is native and never takes the focus: the scene view takes it (a click in
    // the GL window gives it), and its focus frame is drawn around it, outside the GL window.
    setFocusPolicy(Qt::StrongFocus);
    gl_ = new OsgWindow;
    gl_->setFocusTarget(this);
    container_ = QWidget::createWindowContainer(gl_, this);
    container_->setFocusPolicy(Qt::NoFocus);
    container_->setMinimumSize(320, 240);
    layout->addWidget(container_);
  } else {
    notice_ = new QLabel(this);
    notice_->setAlignment(Qt::AlignCenter);
    notice_->setWordWrap(true);
    notice_->setText(
        tr("3D view unavailable: %1.\nEverything else in the station works.").arg(why));
    notice_->setStyleSheet("QLabel { background: #3a3f44; color: #e8e8e8; font-size: 14px; }");
    layout->addWidget(notice_);
  }
}

void SceneView::setSnapshot(std::shared_ptr<const sim::Snapshot> snapshot) {
  if (gl_) gl_->setSnapshot(std::move(snapshot));
}

void SceneView::setOverlayText(const QString& text) {
  have_status_ = false;
  overlay_lines_ = text.split('\n');
  overlay_badge_.clear();
  if (gl_) {
    gl_->setOverlayText(text);
    gl_->setOverlayBadge({}, false);
  }
}

QString SceneView::formatBadge(const OverlayStatus& s) {
  return s.recording ? tr("● REC  %1 stored").arg(s.stored)
                     : tr("○ not recording  %1 stored").arg(s.stored);
}

QStringList SceneView::formatOverlay(const OverlayStatus& s, CameraMode camera,
                                     double measured_fps) {
  auto factor = [](double f) {
    return f <= 0.0 ? tr("as fast as possible") : QStringLiteral("× %1").arg(f, 0, 'f', 2);
  };
  QStringList lines;
  // Paused, the operator steps by 10 ms or one cycle: the time shows to the millisecond.
  QString first = tr("t %1 s").arg(s.time_s, 0, 'f', s.paused ? 3 : 2);
  if (!s.mode.isEmpty()) first += tr("   mode: %1").arg(s.mode);
  if (s.paused) first += tr("   PAUSED");
  lines << first;
  // Paused, nothing is achieved: the measured factor would read 0.
  if (s.paused) {
    lines << tr("speed: requested %1").arg(factor(s.requested_speed));
  } else {
    lines << tr("speed: requested %1, achieved %2")
                 .arg(factor(s.requested_speed),
                      std::isfinite(s.achieved_speed)
                          ? QStringLiteral("× %1").arg(s.achieved_speed, 0, 'f', 2)
                          : tr("–"));
  }
  const char* names[] = {"follow", "orbit", "top"};
  const double fps = std::isfinite(s.fps) ? s.fps : measured_fps;
  lines
      << tr("%1 fps   camera: %2 (F/O/T)").arg(fps, 0, 'f', 0).arg(names[static_cast<int>(camera)]);
  lines << s.notes;
  return lines;
}

void SceneView::setOverlayStatus(const OverlayStatus& status) {
  status_ = status;
  have_status_ = true;
  overlay_lines_ = formatOverlay(status, cameraMode(), measuredFps());
  overlay_badge_ = formatBadge(status);
  if (gl_) {
    gl_->setOverlayText(overlay_lines_.join('\n'));
    gl_->setOverlayBadge(overlay_badge_, status.recording);
  }
}

int SceneView::terrainBatches() const {
  return gl_ ? gl_->terrainBatches() : 0;
}

bool SceneView::badgeBesideLines() const {
  return gl_ ? gl_->badgeBesideLines() : true;
}

double SceneView::measuredFps() const {
  return gl_ ? gl_->measuredFps() : 0.0;
}

QString SceneView::overlayFontFile() {
  return OsgWindow::overlayFontFile();
}

void SceneView::setCameraMode(CameraMode mode) {
  if (gl_) gl_->setCameraMode(mode);
  if (have_status_) setOverlayStatus(status_);
}

CameraMode SceneView::cameraMode() const {
  return gl_ ? gl_->cameraMode() : CameraMode::Follow;
}

void SceneView::setShowMap(bool on) {
  show_map_ = on;
  if (gl_) gl_->setShowMap(on);
}

void SceneView::setShowRays(bool on) {
  show_rays_ = on;
  if (gl_) gl_->setShowRays(on);
}

size_t SceneView::mapPatchesDrawn() const {
  return gl_ ? gl_->mapPatchesDrawn() : 0;
}

size_t SceneView::raysDrawn() const {
  return gl_ ? gl_->raysDrawn() : 0;
}

int SceneView::framesRendered() const {
  return gl_ ? gl_->framesRendered() : 0;
}

double SceneView::renderSeconds() const {
  return gl_ ? gl_->renderSeconds() : 0.0;
}

std::vector<double> SceneView::frameIntervalsMs() const {
  return gl_ ? gl_->frameIntervalsMs() : std::vector<double>{};
}

QImage SceneView::grabView() {
  if (gl_) return gl_->renderImage();
  return grab().toImage();
}

QImage SceneView::grabWithView() {
  QImage img = grab().toImage();
  drawViewInto(img, this);
  return img;
}

void SceneView::drawViewInto(QImage& img, const QWidget* of) {
  if (!gl_) return;
  const QImage view = gl_->renderImage();
  if (view.isNull()) return;
  QPainter p(&img);
  const QRect area(container_->mapTo(of, QPoint(0, 0)), container_->size());
  // A window on the screen shows no alpha: neither does its image.
  p.drawImage(area, view.convertToFormat(QImage::Format_RGB32));
}

}  // namespace ebba::widgets
