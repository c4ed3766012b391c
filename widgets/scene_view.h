// SceneView: the 3D view of the station. Holds the OpenSceneGraph widget where an OpenGL context
// can be made, and otherwise a notice saying why there is no 3D view; the rest of the station
// works either way.
#pragma once

#include <QStringList>
#include <QWidget>
#include <cmath>
#include <memory>

#include "sim/snapshot.h"

class QLabel;

namespace ebba::widgets {

class OsgWindow;

enum class CameraMode { Follow, Orbit, Top };

// The colour of a surface-map height: blue at z_min through cyan, green and yellow to red at
// z_max (a flat map, z_min == z_max, is green).
sim::Color mapHeightColour(float z, float z_min, float z_max);

// What the 3D view's overlay says (the window fills it at display rate; the view formats it).
struct OverlayStatus {
  double time_s = 0.0;
  double requested_speed = 1.0;  // simulated per real second asked for; 0: as fast as possible
  double achieved_speed = NAN;   // measured real-time factor (NaN: unknown)
  bool paused = false;
  QString mode;  // e.g. "manual", "autonomous case-based"
  bool recording = false;
  long long stored = 0;  // experiences stored in this session
  double fps = NAN;      // frames per second; NaN: the view's own measurement
  QStringList notes;     // further lines (e.g. the configurator's note)
};

class SceneView : public QWidget {
  Q_OBJECT
 public:
  // gl: false forces the notice instead of the 3D view (e.g. EBBA_NO_GL=1, tests).
  explicit SceneView(QWidget* parent = nullptr, bool gl = true);

  // Shows this snapshot at the next repaint; cheap, callable at any rate.
  void setSnapshot(std::shared_ptr<const sim::Snapshot> snapshot);
  // Free overlay text; "\n" separates lines (wrapped to the view, never clipped).
  void setOverlayText(const QString& text);
  // The standard overlay: time, mode and pause; requested and achieved speed; fps and camera;
  // the notes; and a badge top right with the recording dot and the stored count.
  void setOverlayStatus(const OverlayStatus& status);
  // The overlay as shown (lines top left, the badge) — also without a 3D view.
  QStringList overlayLines() const { return overlay_lines_; }
  QString overlayBadge() const { return overlay_badge_; }
  static QStringList formatOverlay(const OverlayStatus& status, CameraMode camera,
                                   double measured_fps);
  static QString formatBadge(const OverlayStatus& status);
  // Draw batches of the static terrain (shapes merged per ground tile; 0 without GL).
  int terrainBatches() const;
  // The recording badge top right beside the status lines (false: moved to the bottom right,
  // where it covers none of them; without GL: true).
  bool badgeBesideLines() const;
  // Frames per second of the 3D view over the last second (0 without GL).
  double measuredFps() const;
  // The TrueType font of the overlay (empty: the built-in bitmap font; no vector font found).
  static QString overlayFontFile();
  void setCameraMode(CameraMode mode);
  CameraMode cameraMode() const;
  // The sensed surface map and the sensor rays of the snapshot (OsgWindow::setShowMap).
  void setShowMap(bool on);
  void setShowRays(bool on);
  bool showMap() const { return show_map_; }
  bool showRays() const { return show_rays_; }
  size_t mapPatchesDrawn() const;  // 0 without GL
  size_t raysDrawn() const;
  bool hasGl() const { return gl_ != nullptr; }
  int framesRendered() const;
  double renderSeconds() const;
  std::vector<double> frameIntervalsMs() const;  // the last frames' intervals (none without GL)
  QImage grabView();                             // the rendered 3D image (or the notice)
  // The widget as shown: grab() leaves the native GL window's area empty, this draws the 3D
  // image into it.
  QImage grabWithView();
  // Draws the 3D image into img where the GL window lies, img being a grab of `of` (this widget
  // or one of its ancestors); nothing without GL. What lies around it (the focus frame) stays
  // as grabbed.
  void drawViewInto(QImage& img, const QWidget* of);

  // Whether this process can create an OpenGL context at all.
  static bool openGlAvailable(QString* why = nullptr);

 private:
  OsgWindow* gl_ = nullptr;
  QWidget* container_ = nullptr;  // holds gl_
  QLabel* notice_ = nullptr;
  QStringList overlay_lines_;
  QString overlay_badge_;
  OverlayStatus status_;
  bool have_status_ = false;
  bool show_map_ = false, show_rays_ = false;
};

}  // namespace ebba::widgets
