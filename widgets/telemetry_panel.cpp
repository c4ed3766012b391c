#include "widgets/telemetry_panel.h"

#include <QTabWidget>
#include <QVBoxLayout>

#include "widgets/telemetry_plot.h"

namespace ebba::widgets {

TelemetryPanel::TelemetryPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("telemetryPanel");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  tabs_ = new QTabWidget;
  tabs_->setObjectName("telemetryTabs");
  tabs_->setDocumentMode(true);
  const char* names[3] = {"telemetryPerformance", "telemetryContext", "telemetryBehavior"};
  const QString titles[3] = {tr("Performance p"), tr("Context z"), tr("Behavior b")};
  const QString tips[3] = {tr("The ten performance features of the current evaluation"),
                           tr("The estimated state context"),
                           tr("The behavior parameters the robot walks with")};
  for (int i = 0; i < 3; ++i) {
    plots_[i] = new TelemetryPlot;
    plots_[i]->setObjectName(names[i]);
    tabs_->addTab(plots_[i], titles[i]);
    tabs_->setTabToolTip(i, tips[i]);
  }
  layout->addWidget(tabs_);
}

void TelemetryPanel::setSeries(Group group, const std::vector<FeatureSpec>& series,
                               std::size_t capacity) {
  plot(group)->setSeries(series, capacity);
}

void TelemetryPanel::addSample(Group group, double t, const std::vector<double>& values) {
  plot(group)->addSample(t, values);
}

void TelemetryPanel::clear() {
  for (TelemetryPlot* p : plots_) p->clear();
}

TelemetryPlot* TelemetryPanel::plot(Group group) const {
  return plots_[static_cast<int>(group)];
}

}  // namespace ebba::widgets
