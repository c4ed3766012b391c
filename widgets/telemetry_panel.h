// TelemetryPanel: the station's telemetry dock, three TelemetryPlot tabs for the performance
// features p, the state context z and the behavior parameters b.
#pragma once

#include <QWidget>
#include <vector>

#include "widgets/widget_types.h"

class QTabWidget;

namespace ebba::widgets {

class TelemetryPlot;

class TelemetryPanel : public QWidget {
  Q_OBJECT
 public:
  enum class Group { Performance = 0, Context = 1, Behavior = 2 };

  explicit TelemetryPanel(QWidget* parent = nullptr);

  // The series of each tab (capacity samples of history each).
  void setSeries(Group group, const std::vector<FeatureSpec>& series, std::size_t capacity = 6000);
  // Cheap: appends to the tab's ring buffer; the tab redraws itself when visible.
  void addSample(Group group, double t, const std::vector<double>& values);
  void clear();

  TelemetryPlot* plot(Group group) const;
  QTabWidget* tabs() const { return tabs_; }

 private:
  QTabWidget* tabs_ = nullptr;
  TelemetryPlot* plots_[3] = {};
};

}  // namespace ebba::widgets
