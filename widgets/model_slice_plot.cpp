#include "widgets/model_slice_plot.h"

#include <qwt_legend.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>
#include <qwt_plot_intervalcurve.h>
#include <qwt_symbol.h>

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <algorithm>
#include <cmath>

#include "widgets/input_safety.h"

namespace ebba::widgets {

ModelSlicePlot::ModelSlicePlot(QWidget* parent) : QwtPlot(parent) {
  setObjectName("modelSlicePlot");
  auto* canvas = new QwtPlotCanvas;
  canvas->setPaintAttribute(QwtPlotCanvas::BackingStore, true);
  canvas->setPalette(QColor("#fcfcfc"));
  setCanvas(canvas);
  setMinimumSize(240, 160);

  // The selectors sit above the plot, in a strip the plot layout leaves free.
  selectors_ = new QWidget(this);
  auto* bar = new QHBoxLayout(selectors_);
  bar->setContentsMargins(4, 2, 4, 2);
  bar->setSpacing(4);
  parameter_ = new QComboBox;
  parameter_->setObjectName("sliceParameter");
  parameter_->setToolTip(tr("Behavior parameter along the slice (x); the others stay as applied"));
  feature_ = new QComboBox;
  feature_->setObjectName("sliceFeature");
  feature_->setToolTip(tr("Performance feature predicted by the model (y)"));
  for (QComboBox* c : {parameter_, feature_}) {
    c->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    guardComboKeys(c);
  }
  bar->addWidget(new QLabel(tr("x")));
  bar->addWidget(parameter_, 1);
  bar->addWidget(new QLabel(tr("y")));
  bar->addWidget(feature_, 1);
  connect(parameter_, QOverload<int>::of(&QComboBox::activated), this, [this](int i) {
    emit parameterChanged(i);
    emit selectionChanged(i, feature());
  });
  connect(feature_, QOverload<int>::of(&QComboBox::activated), this, [this](int i) {
    emit featureChanged(i);
    emit selectionChanged(parameter(), i);
  });
  setContentsMargins(0, selectors_->sizeHint().height() + 2, 0, 0);
  hint_ = new QLabel(tr("no experiences near the slice"), canvas);
  hint_->setObjectName("sliceNoObservations");
  hint_->setStyleSheet("QLabel { color: #888; background: transparent; }");
  hint_->move(6, 4);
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
      new QwtSymbol(QwtSymbol::Ellipse, QColor("#d62728"), QPen(Qt::white, 1.0), QSize(8, 8)));
  points_->setZ(mean_->z() + 1);  // the experiences over the mean line
  points_->setLegendAttribute(QwtPlotCurve::LegendShowSymbol, true);
  points_->attach(this);
  points_->setItemAttribute(QwtPlotItem::Legend, false);  // listed once there are points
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
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) p.append(QPointF(x[i], y[i]));
  }
  points_->setSamples(p);
  points_->setItemAttribute(QwtPlotItem::Legend, !p.isEmpty());
  points_->setTitle(tr("experiences (%1)").arg(p.size()));
  hint_->setVisible(p.isEmpty());
  hint_->adjustSize();
  replot();
}

int ModelSlicePlot::observationCount() const {
  return static_cast<int>(points_->dataSize());
}

void ModelSlicePlot::setParameters(const std::vector<FeatureSpec>& parameters, int current) {
  const QSignalBlocker block(parameter_);
  parameter_->clear();
  for (const auto& p : parameters) parameter_->addItem(labelOf(p));
  if (current >= 0 && current < parameter_->count()) parameter_->setCurrentIndex(current);
  placeSelectors();
}

void ModelSlicePlot::setFeatures(const std::vector<FeatureSpec>& features, int current) {
  const QSignalBlocker block(feature_);
  feature_->clear();
  for (const auto& f : features) feature_->addItem(labelOf(f));
  if (current >= 0 && current < feature_->count()) feature_->setCurrentIndex(current);
  placeSelectors();
}

void ModelSlicePlot::setSelection(int parameter, int feature) {
  const QSignalBlocker b1(parameter_);
  const QSignalBlocker b2(feature_);
  if (parameter >= 0 && parameter < parameter_->count()) parameter_->setCurrentIndex(parameter);
  if (feature >= 0 && feature < feature_->count()) feature_->setCurrentIndex(feature);
}

int ModelSlicePlot::parameter() const {
  return parameter_->currentIndex();
}

int ModelSlicePlot::feature() const {
  return feature_->currentIndex();
}

void ModelSlicePlot::resizeEvent(QResizeEvent* event) {
  QwtPlot::resizeEvent(event);
  placeSelectors();
}

void ModelSlicePlot::placeSelectors() {
  const int h = selectors_->sizeHint().height();
  selectors_->setGeometry(0, 0, width(), h);
  if (contentsMargins().top() != h + 2) setContentsMargins(0, h + 2, 0, 0);
}

void ModelSlicePlot::clearSlice() {
  mean_->setSamples(QVector<QPointF>());
  band_->setSamples(QVector<QwtIntervalSample>());
  points_->setSamples(QVector<QPointF>());
  points_->setItemAttribute(QwtPlotItem::Legend, false);
  hint_->setVisible(true);
  replot();
}

int ModelSlicePlot::sliceSize() const {
  return static_cast<int>(mean_->dataSize());
}

}  // namespace ebba::widgets
