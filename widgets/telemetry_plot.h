// TelemetryPlot: live strip charts of named series (performance features, state context,
// behavior parameters), one Qwt plot per unit (m/s, deg/s, W, ...) with its unit on the y axis,
// a legend inside, distinct colours, a shared time axis that pans (drag) and zooms (Ctrl+wheel,
// right-drag box), and a hover readout of time and values. Samples go into a fixed-capacity ring
// buffer (addSample never redraws); a timer redraws at ~25 Hz when there is new data.
#pragma once

#include <QColor>
#include <QString>
#include <QWidget>
#include <vector>

#include "widgets/sample_ring.h"
#include "widgets/widget_types.h"

class QCheckBox;
class QComboBox;
class QGridLayout;
class QListWidget;
class QScrollArea;
class QTimer;
class QToolButton;
class QwtPlot;
class QwtPlotCurve;

namespace ebba::widgets {

class TelemetryPlot : public QWidget {
  Q_OBJECT
 public:
  explicit TelemetryPlot(QWidget* parent = nullptr);

  // The series (all shown at first) and the ring capacity (default 60 s at 100 Hz). Clears data.
  // Series of the same unit share one plot, in the order their unit first appears.
  void setSeries(const std::vector<FeatureSpec>& series, std::size_t capacity = 6000);
  // One sample of every series at time t [s] (values in series order; NaN = no value). Cheap.
  void addSample(double t, const std::vector<double>& values);
  void clear();

  void setSeriesVisible(int series, bool visible);
  bool isSeriesVisible(int series) const;
  // Frozen view while data keeps coming into the buffer.
  void setPaused(bool paused);
  bool isPaused() const { return paused_; }
  // Shows every series scaled to its [min, max] (0..1).
  void setNormalized(bool normalized);
  // The x span followed while live [s] (the "Show" box: 10 s ... all held).
  void setTimeWindow(double seconds);
  double timeWindow() const { return window_s_; }
  // Back to the live view: the newest window_s seconds, y scaled to the data.
  void resetZoom();
  // Shows [from, to] on every plot and leaves the live view, as a pan or zoom by the user does.
  void setTimeRange(double from, double to);
  // Following the newest data (not panned, zoomed or paused).
  bool isLive() const { return live_ && !paused_; }

  // The unit groups: one plot each.
  int plotCount() const { return static_cast<int>(groups_.size()); }
  QwtPlot* unitPlot(int group) const;
  QString unitOf(int group) const;
  // The group (plot) a series is drawn in; -1 for an unknown series.
  int groupOf(int series) const;
  QColor seriesColour(int series) const;
  // The hover readout of a plot at time t: the time of the nearest held sample and the value
  // of every shown series of the group with its unit.
  QString readoutAt(int group, double t) const;

  // Every held sample (the whole ring, not only the view) of the shown series: "t [s]", then
  // one column "name [unit]" per series.
  bool exportCsv(const QString& file, QString* error = nullptr) const;
  // The plots stacked in one image, with their legends, axis titles and units.
  bool exportPng(const QString& file, QString* error = nullptr) const;

  const SampleRing& buffer() const { return ring_; }
  int redrawCount() const { return redraws_; }
  // The first plot (nullptr without series).
  QwtPlot* plot() const { return unitPlot(0); }

 public slots:
  // Redraws now (the timer calls it when there is new data and the view is not paused).
  void redraw();

 protected:
  void showEvent(QShowEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  struct Group {
    QString unit;
    std::vector<int> series;
    QwtPlot* plot = nullptr;
  };

  void onTick();
  void rebuildList();
  void rebuildPlots();
  void reflow();
  void updateAxisTitles();
  // A pan or zoom in one plot: every plot follows its time range.
  void onUserRange(int group);
  std::pair<double, double> liveRange() const;
  double shown(int series, double v) const;
  void onExportCsv();
  void onExportPng();

  std::vector<FeatureSpec> specs_;
  std::vector<QwtPlotCurve*> curves_;
  std::vector<int> group_of_;
  std::vector<int> colour_index_;  // index of the series within its plot (its colour)
  std::vector<bool> visible_;
  std::vector<Group> groups_;
  SampleRing ring_;
  bool dirty_ = false, paused_ = false, normalized_ = false, live_ = true;
  bool syncing_ = false;
  double window_s_ = 30.0;
  int redraws_ = 0;
  int columns_ = 0;

  QListWidget* list_ = nullptr;
  QScrollArea* scroll_ = nullptr;
  QWidget* plots_box_ = nullptr;
  QGridLayout* plots_grid_ = nullptr;
  QTimer* timer_ = nullptr;
  QToolButton* pause_ = nullptr;
  QToolButton* live_button_ = nullptr;
  QCheckBox* normalize_ = nullptr;
  QComboBox* window_box_ = nullptr;
};

}  // namespace ebba::widgets
