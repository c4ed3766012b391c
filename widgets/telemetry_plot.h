// TelemetryPlot: a live strip chart of named series (performance features, state context,
// behavior parameters) on a raster Qwt canvas. Samples go into a fixed-capacity ring buffer
// (addSample never redraws); a timer redraws at ~25 Hz when there is new data.
#pragma once

#include <QColor>
#include <QWidget>
#include <vector>

#include "widgets/sample_ring.h"
#include "widgets/widget_types.h"

class QCheckBox;
class QListWidget;
class QTimer;
class QToolButton;
class QwtPlot;
class QwtPlotCurve;
class QwtPlotZoomer;

namespace ebba::widgets {

class TelemetryPlot : public QWidget {
  Q_OBJECT
 public:
  explicit TelemetryPlot(QWidget* parent = nullptr);

  // The series (all shown at first) and the ring capacity (default 60 s at 100 Hz). Clears data.
  void setSeries(const std::vector<FeatureSpec>& series, std::size_t capacity = 6000);
  // One sample of every series at time t [s] (values in series order; NaN = no value). Cheap.
  void addSample(double t, const std::vector<double>& values);
  void clear();

  void setSeriesVisible(int series, bool visible);
  bool isSeriesVisible(int series) const;
  // Frozen view while data keeps coming into the buffer.
  void setPaused(bool paused);
  bool isPaused() const { return paused_; }
  // Shows every series scaled to its [min, max] (0..1) so different units share one axis.
  void setNormalized(bool normalized);
  // The x span followed while not zoomed [s].
  void setTimeWindow(double seconds);
  void resetZoom();

  // The visible series over the visible time range: "t [s]", then one column per series.
  bool exportCsv(const QString& file, QString* error = nullptr) const;
  bool exportPng(const QString& file, QString* error = nullptr) const;

  const SampleRing& buffer() const { return ring_; }
  int redrawCount() const { return redraws_; }
  QwtPlot* plot() const { return plot_; }

 public slots:
  // Redraws now (the timer calls it when there is new data and the view is not paused).
  void redraw();

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  void onTick();
  void rebuildList();
  bool zoomed() const;
  // [from, to] of the samples in view.
  std::pair<double, double> visibleRange() const;
  double shown(int series, double v) const;
  void onExportCsv();
  void onExportPng();

  std::vector<FeatureSpec> specs_;
  std::vector<QwtPlotCurve*> curves_;
  std::vector<bool> visible_;
  SampleRing ring_;
  bool dirty_ = false, paused_ = false, normalized_ = false;
  double window_s_ = 30.0;
  int redraws_ = 0;

  QListWidget* list_ = nullptr;
  QwtPlot* plot_ = nullptr;
  QwtPlotZoomer* zoomer_ = nullptr;
  QTimer* timer_ = nullptr;
  QToolButton* pause_ = nullptr;
  QCheckBox* normalize_ = nullptr;
};

}  // namespace ebba::widgets
