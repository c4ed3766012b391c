#include "widgets/scene_view.h"

#include <QLabel>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QVBoxLayout>

#include "widgets/osg_widget.h"

namespace ebba::widgets {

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
    gl_ = new OsgWidget(this);
    layout->addWidget(gl_);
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
  if (gl_) gl_->setOverlayText(text);
}

void SceneView::setCameraMode(CameraMode mode) {
  if (gl_) gl_->setCameraMode(mode);
}

CameraMode SceneView::cameraMode() const {
  return gl_ ? gl_->cameraMode() : CameraMode::Follow;
}

int SceneView::framesRendered() const {
  return gl_ ? gl_->framesRendered() : 0;
}

double SceneView::renderSeconds() const {
  return gl_ ? gl_->renderSeconds() : 0.0;
}

QImage SceneView::grabView() {
  if (gl_) return gl_->grabFramebuffer();
  return grab().toImage();
}

}  // namespace ebba::widgets
