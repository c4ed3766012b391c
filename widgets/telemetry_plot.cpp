#include "widgets/telemetry_plot.h"

#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>
#include <qwt_plot_renderer.h>
#include <qwt_plot_zoomer.h>

#include <QCheckBox>
#include <QFile>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QImage>
#include <QListWidget>
#include <QMessageBox>
#include <QPainter>
#include <QPixmap>
#include <QSplitter>
#include <QTextStream>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace ebba::widgets {

namespace {

QColor seriesColour(int i) {
  static const QColor palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  const int n = static_cast<int>(sizeof(palette) / sizeof(palette[0]));
  QColor c = palette[i % n];
  if (i >= n) c = c.darker(140);  // a second round of the palette
  return c;
}

}  // namespace

TelemetryPlot::TelemetryPlot(QWidget* parent) : QWidget(parent) {
  setObjectName("telemetryPlot");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(2);

  auto* bar = new QHBoxLayout;
  bar->setSpacing(2);
  auto tool = [&](const QString& text, const QString& tip, const char* name) {
    auto* b = new QToolButton;
    b->setText(text);
    b->setToolTip(tip);
    b->setObjectName(name);
    b->setAutoRaise(true);
    bar->addWidget(b);
    return b;
  };
  pause_ = tool(tr("Pause"), tr("Freeze the view; data keeps being recorded"), "telemetryPause");
  pause_->setCheckable(true);
  connect(pause_, &QToolButton::toggled, this, &TelemetryPlot::setPaused);
  auto* reset = tool(tr("Reset zoom"), tr("Back to the live view (or right-click the plot)"),
                     "telemetryResetZoom");
  connect(reset, &QToolButton::clicked, this, &TelemetryPlot::resetZoom);
  normalize_ = new QCheckBox(tr("Normalized"));
  normalize_->setObjectName("telemetryNormalize");
  normalize_->setToolTip(tr("Scale every series to its range [min, max] -> [0, 1]"));
  connect(normalize_, &QCheckBox::toggled, this, &TelemetryPlot::setNormalized);
  bar->addWidget(normalize_);
  bar->addStretch(1);
  connect(tool(tr("CSV…"), tr("Export the visible series as CSV"), "telemetryCsv"),
          &QToolButton::clicked, this, &TelemetryPlot::onExportCsv);
  connect(tool(tr("PNG…"), tr("Export the plot as an image"), "telemetryPng"),
          &QToolButton::clicked, this, &TelemetryPlot::onExportPng);
  layout->addLayout(bar);

  auto* split = new QSplitter(Qt::Horizontal);
  list_ = new QListWidget;
  list_->setObjectName("telemetrySeries");
  list_->setToolTip(tr("Series to show"));
  list_->setMinimumWidth(120);
  list_->setMaximumWidth(200);
  connect(list_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    setSeriesVisible(list_->row(item), item->checkState() == Qt::Checked);
  });
  split->addWidget(list_);

  plot_ = new QwtPlot;
  plot_->setObjectName("telemetryQwtPlot");
  auto* canvas = new QwtPlotCanvas;  // raster (software) canvas with a backing store
  canvas->setPaintAttribute(QwtPlotCanvas::BackingStore, true);
  canvas->setFrameStyle(QFrame::Box | QFrame::Plain);
  canvas->setPalette(QColor("#fcfcfc"));
  plot_->setCanvas(canvas);
  plot_->setAutoReplot(false);
  plot_->setAxisTitle(QwtPlot::xBottom, tr("t [s]"));
  QFont axis_font = plot_->axisFont(QwtPlot::xBottom);
  axis_font.setPointSizeF(axis_font.pointSizeF() * 0.85);
  plot_->setAxisFont(QwtPlot::xBottom, axis_font);
  plot_->setAxisFont(QwtPlot::yLeft, axis_font);
  plot_->setMinimumSize(200, 120);
  auto* grid = new QwtPlotGrid;
  grid->setMajorPen(QColor("#dddddd"), 0, Qt::DotLine);
  grid->attach(plot_);
  zoomer_ = new QwtPlotZoomer(canvas);
  zoomer_->setRubberBandPen(QColor("#444444"));
  zoomer_->setTrackerMode(QwtPicker::AlwaysOff);
  zoomer_->setMousePattern(QwtEventPattern::MouseSelect3, Qt::NoButton);
  split->addWidget(plot_);
  split->setStretchFactor(1, 1);
  split->setSizes({140, 400});
  layout->addWidget(split, 1);

  timer_ = new QTimer(this);
  timer_->setInterval(40);  // 25 Hz
  connect(timer_, &QTimer::timeout, this, &TelemetryPlot::onTick);
  timer_->start();
}

void TelemetryPlot::setSeries(const std::vector<FeatureSpec>& series, std::size_t capacity) {
  for (QwtPlotCurve* c : curves_) {
    c->detach();
    delete c;
  }
  curves_.clear();
  specs_ = series;
  visible_.assign(specs_.size(), true);
  ring_.reset(capacity, specs_.size());
  for (size_t i = 0; i < specs_.size(); ++i) {
    auto* c = new QwtPlotCurve(labelOf(specs_[i]));
    c->setPen(seriesColour(static_cast<int>(i)), 1.5);
    c->setPaintAttribute(QwtPlotCurve::ClipPolygons, true);
    c->setPaintAttribute(QwtPlotCurve::FilterPoints, true);
    c->setRenderHint(QwtPlotItem::RenderAntialiased, false);
    c->attach(plot_);
    curves_.push_back(c);
  }
  rebuildList();
  dirty_ = true;
}

void TelemetryPlot::rebuildList() {
  const QSignalBlocker block(list_);
  list_->clear();
  for (size_t i = 0; i < specs_.size(); ++i) {
    auto* item = new QListWidgetItem(labelOf(specs_[i]), list_);
    QPixmap swatch(10, 10);
    swatch.fill(seriesColour(static_cast<int>(i)));
    item->setIcon(QIcon(swatch));
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(visible_[i] ? Qt::Checked : Qt::Unchecked);
    item->setToolTip(
        tr("%1, range [%2, %3]").arg(labelOf(specs_[i])).arg(specs_[i].min).arg(specs_[i].max));
  }
}

void TelemetryPlot::addSample(double t, const std::vector<double>& values) {
  ring_.push(t, values);
  dirty_ = true;
}

void TelemetryPlot::clear() {
  ring_.clear();
  dirty_ = true;
}

void TelemetryPlot::setSeriesVisible(int i, bool visible) {
  if (i < 0 || i >= static_cast<int>(specs_.size())) return;
  visible_[i] = visible;
  curves_[i]->setVisible(visible);
  if (QListWidgetItem* item = list_->item(i)) {
    const QSignalBlocker block(list_);
    item->setCheckState(visible ? Qt::Checked : Qt::Unchecked);
  }
  dirty_ = true;
  if (paused_) plot_->replot();
}

bool TelemetryPlot::isSeriesVisible(int i) const {
  return i >= 0 && i < static_cast<int>(visible_.size()) && visible_[i];
}

void TelemetryPlot::setPaused(bool paused) {
  paused_ = paused;
  if (pause_->isChecked() != paused) {
    const QSignalBlocker block(pause_);
    pause_->setChecked(paused);
  }
  pause_->setText(paused ? tr("Resume") : tr("Pause"));
  if (!paused) dirty_ = true;
}

void TelemetryPlot::setNormalized(bool normalized) {
  normalized_ = normalized;
  if (normalize_->isChecked() != normalized) {
    const QSignalBlocker block(normalize_);
    normalize_->setChecked(normalized);
  }
  redraw();
}

void TelemetryPlot::setTimeWindow(double seconds) {
  window_s_ = std::max(seconds, 0.1);
  dirty_ = true;
}

void TelemetryPlot::resetZoom() {
  zoomer_->zoom(0);
  redraw();
}

bool TelemetryPlot::zoomed() const {
  return zoomer_->zoomRectIndex() > 0;
}

double TelemetryPlot::shown(int i, double v) const {
  if (!normalized_) return v;
  const double span = specs_[i].max - specs_[i].min;
  return span > 0.0 ? (v - specs_[i].min) / span : v;
}

std::pair<double, double> TelemetryPlot::visibleRange() const {
  if (paused_ || zoomed()) {
    const QwtInterval x = plot_->axisInterval(QwtPlot::xBottom);
    return {x.minValue(), x.maxValue()};
  }
  if (ring_.size() == 0) return {0.0, window_s_};
  const double last = ring_.time(ring_.size() - 1);
  return {std::max(ring_.time(0), last - window_s_), last};
}

void TelemetryPlot::onTick() {
  if (dirty_ && !paused_ && isVisible()) redraw();
}

void TelemetryPlot::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  if (dirty_ && !paused_) redraw();
}

void TelemetryPlot::redraw() {
  const bool follow = !zoomed();
  const auto [from, to] = visibleRange();
  // Everything from the start of the window on, so that zooming out shows the rest as well.
  const double keep_from = follow ? from : -INFINITY;
  for (size_t s = 0; s < curves_.size(); ++s) {
    if (!visible_[s]) continue;
    QVector<QPointF> points;
    points.reserve(static_cast<int>(ring_.size()));
    for (size_t i = 0; i < ring_.size(); ++i) {
      const double t = ring_.time(i);
      if (t < keep_from) continue;
      const double v = ring_.value(i, s);
      if (std::isfinite(v)) points.append(QPointF(t, shown(static_cast<int>(s), v)));
    }
    curves_[s]->setSamples(points);
  }
  if (follow) {
    plot_->setAxisScale(QwtPlot::xBottom, from, to > from ? to : from + 1.0);
    if (normalized_)
      plot_->setAxisScale(QwtPlot::yLeft, -0.05, 1.05);
    else
      plot_->setAxisAutoScale(QwtPlot::yLeft, true);
  }
  plot_->replot();
  if (follow) zoomer_->setZoomBase(false);
  dirty_ = false;
  ++redraws_;
}

bool TelemetryPlot::exportCsv(const QString& file, QString* error) const {
  QFile f(file);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) {
    if (error) *error = tr("Cannot write %1: %2").arg(file, f.errorString());
    return false;
  }
  QTextStream out(&f);
  out.setRealNumberPrecision(10);
  std::vector<size_t> columns;
  out << "t [s]";
  for (size_t s = 0; s < specs_.size(); ++s) {
    if (!visible_[s]) continue;
    columns.push_back(s);
    out << ',' << labelOf(specs_[s]);
  }
  out << '\n';
  const auto [from, to] = visibleRange();
  for (size_t i = 0; i < ring_.size(); ++i) {
    const double t = ring_.time(i);
    if (t < from || t > to) continue;
    out << t;
    for (size_t s : columns) {
      const double v = ring_.value(i, s);
      out << ',';
      if (std::isfinite(v)) out << v;
    }
    out << '\n';
  }
  out.flush();
  if (f.error() != QFile::NoError) {
    if (error) *error = tr("Cannot write %1: %2").arg(file, f.errorString());
    return false;
  }
  return true;
}

bool TelemetryPlot::exportPng(const QString& file, QString* error) const {
  QImage image(plot_->size() * 2, QImage::Format_ARGB32);
  image.setDevicePixelRatio(2.0);
  image.fill(Qt::white);
  QwtPlotRenderer renderer;
  renderer.setDiscardFlag(QwtPlotRenderer::DiscardBackground, false);
  QPainter painter(&image);
  renderer.render(plot_, &painter, QRectF(QPointF(0, 0), QSizeF(plot_->size())));
  painter.end();
  if (!image.save(file, "PNG")) {
    if (error) *error = tr("Cannot write %1").arg(file);
    return false;
  }
  return true;
}

void TelemetryPlot::onExportCsv() {
  const QString file =
      QFileDialog::getSaveFileName(this, tr("Export visible series"), {}, tr("CSV (*.csv)"));
  if (file.isEmpty()) return;
  QString error;
  if (!exportCsv(file, &error)) QMessageBox::warning(this, tr("Export CSV"), error);
}

void TelemetryPlot::onExportPng() {
  const QString file = QFileDialog::getSaveFileName(this, tr("Export plot"), {}, tr("PNG (*.png)"));
  if (file.isEmpty()) return;
  QString error;
  if (!exportPng(file, &error)) QMessageBox::warning(this, tr("Export PNG"), error);
}

}  // namespace ebba::widgets
