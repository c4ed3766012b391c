#include "widgets/model_slice_plot.h"

#include <qwt_legend.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>
#include <qwt_plot_intervalcurve.h>
#include <qwt_symbol.h>

#include <algorithm>

namespace ebba::widgets {

ModelSlicePlot::ModelSlicePlot(QWidget* parent) : QwtPlot(parent) {
  setObjectName("modelSlicePlot");
  auto* canvas = new QwtPlotCanvas;
  canvas->setPaintAttribute(QwtPlotCanvas::BackingStore, true);
  canvas->setPalette(QColor("#fcfcfc"));
  setCanvas(canvas);
  setMinimumSize(200, 140);
  QFont f = axisFont(QwtPlot::xBottom);
  f.setPointSizeF(f.pointSizeF() * 0.85);
  setAxisFont(QwtPlot::xBottom, f);
  setAxisFont(QwtPlot::yLeft, f);
  auto* grid = new QwtPlotGrid;
  grid->setMajorPen(QColor("#dddddd"), 0, Qt::DotLine);
  grid->attach(this);

  band_ = new QwtPlotIntervalCurve(tr("uncertainty"));
  band_->setPen(QPen(Qt::NoPen));
  band_->setBrush(QColor(31, 119, 180, 60));
  band_->attach(this);
  mean_ = new QwtPlotCurve(tr("mean"));
  mean_->setPen(QColor("#1f77b4"), 2.0);
  mean_->setRenderHint(QwtPlotItem::RenderAntialiased, true);
  mean_->attach(this);
  points_ = new QwtPlotCurve(tr("experiences"));
  points_->setStyle(QwtPlotCurve::NoCurve);
  points_->setSymbol(
      new QwtSymbol(QwtSymbol::Ellipse, QColor("#d62728"), QPen(Qt::NoPen), QSize(5, 5)));
  points_->attach(this);
  insertLegend(new QwtLegend, QwtPlot::BottomLegend);
  setToolTip(tr("Model slice: predicted mean with its uncertainty band"));
}

void ModelSlicePlot::setSlice(const QString& x_label, const QString& y_label,
                              const std::vector<double>& x, const std::vector<double>& mean,
                              const std::vector<double>& sigma, double band_sigmas) {
  const size_t n = std::min({x.size(), mean.size(), sigma.size()});
  QVector<QPointF> line;
  QVector<QwtIntervalSample> band;
  line.reserve(static_cast<int>(n));
  band.reserve(static_cast<int>(n));
  for (size_t i = 0; i < n; ++i) {
    line.append(QPointF(x[i], mean[i]));
    const double d = band_sigmas * std::abs(sigma[i]);
    band.append(QwtIntervalSample(x[i], mean[i] - d, mean[i] + d));
  }
  mean_->setSamples(line);
  band_->setSamples(band);
  band_->setTitle(tr("mean ± %1σ").arg(band_sigmas));
  setAxisTitle(QwtPlot::xBottom, x_label);
  setAxisTitle(QwtPlot::yLeft, y_label);
  replot();
}

void ModelSlicePlot::setObservations(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = std::min(x.size(), y.size());
  QVector<QPointF> p;
  p.reserve(static_cast<int>(n));
  for (size_t i = 0; i < n; ++i) p.append(QPointF(x[i], y[i]));
  points_->setSamples(p);
  replot();
}

void ModelSlicePlot::clearSlice() {
  mean_->setSamples(QVector<QPointF>());
  band_->setSamples(QVector<QwtIntervalSample>());
  points_->setSamples(QVector<QPointF>());
  replot();
}

int ModelSlicePlot::sliceSize() const {
  return static_cast<int>(mean_->dataSize());
}

}  // namespace ebba::widgets
