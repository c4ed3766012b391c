#include "widgets/telemetry_plot.h"

#include <qwt_picker_machine.h>
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>
#include <qwt_plot_legenditem.h>
#include <qwt_plot_magnifier.h>
#include <qwt_plot_panner.h>
#include <qwt_plot_picker.h>
#include <qwt_plot_renderer.h>
#include <qwt_scale_widget.h>
#include <qwt_text.h>

#include <QCheckBox>
#include <QComboBox>
#include <QEvent>
#include <QFile>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QImage>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPainter>
#include <QPixmap>
#include <QScrollArea>
#include <QSplitter>
#include <QTextStream>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <functional>

#include "widgets/input_safety.h"
#include "widgets/plot_readout.h"

namespace ebba::widgets {

namespace {

constexpr int kPlotMinHeight = 110;
constexpr int kPlotMinWidth = 240;

// A fixed qualitative palette (Tableau 10, then a darker second set): the i-th series of a plot
// gets colour i, so no colour repeats within a plot of up to 20 series; beyond that the hue
// steps by the golden angle.
QColor paletteColour(int i) {
  static const char* const palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                        "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf",
                                        "#0b3d91", "#a05000", "#145a14", "#7a1010", "#4b2a78",
                                        "#4a2d24", "#a0306e", "#3a3a3a", "#6b6b00", "#006b78"};
  const int n = static_cast<int>(sizeof(palette) / sizeof(palette[0]));
  if (i < n) return QColor(palette[i]);
  return QColor::fromHsvF(std::fmod(0.07 + 0.618034 * i, 1.0), 0.75, 0.7);
}

QString unitLabel(const std::string& unit) {
  return unit.empty() ? QStringLiteral("–") : QString::fromStdString(unit);
}

// Panner and magnifier that report a user change of the axes.
class Panner : public QwtPlotPanner {
 public:
  Panner(QWidget* canvas, std::function<void()> changed)
      : QwtPlotPanner(canvas), changed_(std::move(changed)) {}

 protected:
  void moveCanvas(int dx, int dy) override {
    QwtPlotPanner::moveCanvas(dx, dy);
    changed_();
  }

 private:
  std::function<void()> changed_;
};

class Magnifier : public QwtPlotMagnifier {
 public:
  Magnifier(QWidget* canvas, std::function<void()> changed)
      : QwtPlotMagnifier(canvas), changed_(std::move(changed)) {}

 protected:
  void rescale(double factor) override {
    QwtPlotMagnifier::rescale(factor);
    changed_();
  }

 private:
  std::function<void()> changed_;
};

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
  live_button_ = tool(tr("Live"),
                      tr("Back to the live view after panning or zooming (or double-click a plot)"),
                      "telemetryResetZoom");
  connect(live_button_, &QToolButton::clicked, this, &TelemetryPlot::resetZoom);
  auto* show_label = new QLabel(tr("Show"));
  bar->addWidget(show_label);
  window_box_ = new QComboBox;
  window_box_->setObjectName("telemetryWindow");
  window_box_->setToolTip(tr("The time span the live view follows"));
  const std::pair<const char*, double> spans[] = {
      {"10 s", 10.0},   {"30 s", 30.0},    {"1 min", 60.0},  {"2 min", 120.0},
      {"5 min", 300.0}, {"10 min", 600.0}, {"all held", 1e9}};
  for (const auto& [text, seconds] : spans) window_box_->addItem(tr(text), seconds);
  window_box_->setCurrentIndex(1);
  connect(window_box_, QOverload<int>::of(&QComboBox::activated), this,
          [this](int i) { setTimeWindow(window_box_->itemData(i).toDouble()); });
  guardComboKeys(window_box_);
  bar->addWidget(window_box_);
  normalize_ = new QCheckBox(tr("Normalized"));
  normalize_->setObjectName("telemetryNormalize");
  normalize_->setToolTip(tr("Scale every series to its range [min, max] -> [0, 1]"));
  connect(normalize_, &QCheckBox::toggled, this, &TelemetryPlot::setNormalized);
  bar->addWidget(normalize_);
  bar->addStretch(1);
  auto* help = new QLabel(tr("drag: pan · Ctrl+wheel: zoom time · right-drag: zoom box"));
  help->setStyleSheet("color: #777;");
  help->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // the first to go
  bar->addWidget(help);
  connect(tool(tr("CSV…"), tr("Export the whole held history of the shown series as CSV"),
               "telemetryCsv"),
          &QToolButton::clicked, this, &TelemetryPlot::onExportCsv);
  connect(tool(tr("PNG…"), tr("Export the plots (with legends) as an image"), "telemetryPng"),
          &QToolButton::clicked, this, &TelemetryPlot::onExportPng);
  layout->addLayout(bar);

  auto* split = new QSplitter(Qt::Horizontal);
  split->setChildrenCollapsible(true);
  list_ = new QListWidget;
  list_->setObjectName("telemetrySeries");
  list_->setToolTip(tr("Series to show"));
  list_->setMinimumWidth(90);
  list_->setMaximumWidth(200);
  connect(list_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    setSeriesVisible(list_->row(item), item->checkState() == Qt::Checked);
  });
  split->addWidget(list_);

  scroll_ = new QScrollArea;
  scroll_->setObjectName("telemetryPlots");
  scroll_->setWidgetResizable(true);
  scroll_->setFrameShape(QFrame::NoFrame);
  scroll_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  plots_box_ = new QWidget;
  plots_grid_ = new QGridLayout(plots_box_);
  plots_grid_->setContentsMargins(0, 0, 0, 0);
  plots_grid_->setSpacing(4);
  scroll_->setWidget(plots_box_);
  scroll_->viewport()->installEventFilter(this);
  scroll_->setMinimumSize(kPlotMinWidth, kPlotMinHeight);
  split->addWidget(scroll_);
  split->setStretchFactor(1, 1);
  split->setSizes({140, 600});
  layout->addWidget(split, 1);

  timer_ = new QTimer(this);
  timer_->setInterval(40);  // 25 Hz
  connect(timer_, &QTimer::timeout, this, &TelemetryPlot::onTick);
  timer_->start();
}

void TelemetryPlot::setSeries(const std::vector<FeatureSpec>& series, std::size_t capacity) {
  specs_ = series;
  visible_.assign(specs_.size(), true);
  ring_.reset(capacity, specs_.size());
  // Group by unit, in the order units first appear.
  groups_.clear();
  group_of_.assign(specs_.size(), -1);
  colour_index_.assign(specs_.size(), 0);
  for (size_t i = 0; i < specs_.size(); ++i) {
    const QString unit = unitLabel(specs_[i].unit);
    auto it = std::find_if(groups_.begin(), groups_.end(),
                           [&](const Group& g) { return g.unit == unit; });
    if (it == groups_.end()) {
      groups_.push_back({unit, {}, nullptr});
      it = groups_.end() - 1;
    }
    colour_index_[i] = static_cast<int>(it->series.size());
    it->series.push_back(static_cast<int>(i));
    group_of_[i] = static_cast<int>(it - groups_.begin());
  }
  rebuildPlots();
  rebuildList();
  live_ = true;
  dirty_ = true;
}

void TelemetryPlot::rebuildPlots() {
  // The curves belong to their plots; deleting a plot deletes them.
  curves_.assign(specs_.size(), nullptr);
  while (QLayoutItem* item = plots_grid_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  QFont axis_font = font();
  axis_font.setPointSizeF(axis_font.pointSizeF() * 0.85);
  for (size_t g = 0; g < groups_.size(); ++g) {
    Group& group = groups_[g];
    auto* plot = new QwtPlot;
    plot->setObjectName("telemetryQwtPlot_" + group.unit);
    auto* canvas = new QwtPlotCanvas;  // raster (software) canvas with a backing store
    canvas->setPaintAttribute(QwtPlotCanvas::BackingStore, true);
    canvas->setFrameStyle(QFrame::Box | QFrame::Plain);
    canvas->setPalette(QColor("#fcfcfc"));
    canvas->installEventFilter(this);
    plot->setCanvas(canvas);
    plot->setAutoReplot(false);
    plot->setAxisFont(QwtPlot::xBottom, axis_font);
    plot->setAxisFont(QwtPlot::yLeft, axis_font);
    QwtText x_title(tr("t [s]"));
    x_title.setFont(axis_font);
    plot->setAxisTitle(QwtPlot::xBottom, x_title);
    plot->setAxisMaxMajor(QwtPlot::yLeft, 4);  // readable ticks on a short plot
    plot->setAxisMaxMajor(QwtPlot::xBottom, 6);
    plot->setMinimumSize(kPlotMinWidth, kPlotMinHeight);
    auto* grid = new QwtPlotGrid;
    grid->setMajorPen(QColor("#dddddd"), 0, Qt::DotLine);
    grid->attach(plot);
    for (int s : group.series) {
      auto* c = new QwtPlotCurve(QString::fromStdString(specs_[s].name));
      c->setPen(paletteColour(colour_index_[s]), 1.6);
      c->setPaintAttribute(QwtPlotCurve::ClipPolygons, true);
      c->setPaintAttribute(QwtPlotCurve::FilterPoints, true);
      c->setRenderHint(QwtPlotItem::RenderAntialiased, false);
      c->setLegendAttribute(QwtPlotCurve::LegendShowLine, true);
      c->attach(plot);
      curves_[s] = c;
    }
    // The legend inside the canvas: on screen, and in every PNG the renderer makes.
    auto* legend = new QwtPlotLegendItem;
    legend->setAlignment(Qt::AlignTop | Qt::AlignRight);
    legend->setMaxColumns(group.series.size() > 4 ? 3 : 2);
    legend->setBackgroundMode(QwtPlotLegendItem::LegendBackground);
    legend->setBackgroundBrush(QColor(255, 255, 255, 210));
    legend->setBorderPen(QPen(QColor("#bbbbbb")));
    legend->setBorderRadius(3);
    legend->setMargin(2);
    legend->setSpacing(2);
    legend->setItemMargin(1);
    QFont legend_font = axis_font;
    legend->setFont(legend_font);
    legend->attach(plot);

    const int index = static_cast<int>(g);
    new Panner(canvas, [this, index] { onUserRange(index); });
    auto* magnifier = new Magnifier(canvas, [this, index] { onUserRange(index); });
    magnifier->setAxisEnabled(QwtPlot::yLeft, false);   // the wheel zooms time
    magnifier->setWheelModifiers(Qt::ControlModifier);  // plain wheel scrolls the plots
    magnifier->setMouseButton(Qt::NoButton);
    auto* box = new QwtPlotPicker(QwtPlot::xBottom, QwtPlot::yLeft, QwtPicker::RectRubberBand,
                                  QwtPicker::AlwaysOff, canvas);
    box->setStateMachine(new QwtPickerDragRectMachine);
    box->setMousePattern(QwtEventPattern::MouseSelect1, Qt::RightButton);
    box->setRubberBandPen(QColor("#444444"));
    connect(box, QOverload<const QRectF&>::of(&QwtPlotPicker::selected), this,
            [this, plot](const QRectF& box_rect) {
              const QRectF r = box_rect.normalized();
              if (r.width() <= 0.0 || r.height() <= 0.0) return;
              plot->setAxisScale(QwtPlot::yLeft, r.top(), r.bottom());
              setTimeRange(r.left(), r.right());
            });
    new PlotReadout(canvas, [this, index](double t) { return readoutAt(index, t); });
    group.plot = plot;
  }
  updateAxisTitles();
  columns_ = 0;
  reflow();
}

void TelemetryPlot::updateAxisTitles() {
  // Small, plain titles: the unit (the legend names the series), short enough for a short plot.
  QFont title_font = font();
  title_font.setPointSizeF(title_font.pointSizeF() * 0.85);
  for (Group& g : groups_) {
    QString text;
    if (normalized_) {
      text = tr("normalized");
    } else {
      text = QStringLiteral("[%1]").arg(g.unit);
    }
    QwtText title(text);
    title.setFont(title_font);
    g.plot->setAxisTitle(QwtPlot::yLeft, title);
  }
}

void TelemetryPlot::reflow() {
  // As many columns as fit (PlotJuggler's grid): at least kPlotMinWidth each, at most 3.
  const int width = scroll_->viewport()->width();
  const int columns = std::clamp(width / (kPlotMinWidth + 20), 1, 3);
  if (columns == columns_ && plots_grid_->count() == static_cast<int>(groups_.size())) return;
  columns_ = columns;
  for (const Group& g : groups_) plots_grid_->removeWidget(g.plot);
  int shown = 0;
  for (const Group& g : groups_) {
    const bool any =
        std::any_of(g.series.begin(), g.series.end(), [this](int s) { return visible_[s]; });
    g.plot->setVisible(any);
    if (!any) continue;
    plots_grid_->addWidget(g.plot, shown / columns, shown % columns);
    ++shown;
  }
  for (int c = 0; c < 3; ++c) plots_grid_->setColumnStretch(c, c < columns ? 1 : 0);
}

void TelemetryPlot::rebuildList() {
  const QSignalBlocker block(list_);
  list_->clear();
  for (size_t i = 0; i < specs_.size(); ++i) {
    auto* item = new QListWidgetItem(labelOf(specs_[i]), list_);
    QPixmap swatch(12, 12);
    swatch.fill(seriesColour(static_cast<int>(i)));
    item->setIcon(QIcon(swatch));
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(visible_[i] ? Qt::Checked : Qt::Unchecked);
    item->setToolTip(
        tr("%1, range [%2, %3]").arg(labelOf(specs_[i])).arg(specs_[i].min).arg(specs_[i].max));
  }
}

QwtPlot* TelemetryPlot::unitPlot(int group) const {
  return group >= 0 && group < plotCount() ? groups_[group].plot : nullptr;
}

QString TelemetryPlot::unitOf(int group) const {
  return group >= 0 && group < plotCount() ? groups_[group].unit : QString();
}

int TelemetryPlot::groupOf(int series) const {
  return series >= 0 && series < static_cast<int>(group_of_.size()) ? group_of_[series] : -1;
}

QColor TelemetryPlot::seriesColour(int series) const {
  if (series < 0 || series >= static_cast<int>(colour_index_.size())) return {};
  return paletteColour(colour_index_[series]);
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
  columns_ = 0;  // a plot may appear or go
  reflow();
  dirty_ = true;
  if (paused_) redraw();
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
  updateAxisTitles();
  redraw();
}

void TelemetryPlot::setTimeWindow(double seconds) {
  window_s_ = std::max(seconds, 0.1);
  int best = -1;
  for (int i = 0; i < window_box_->count(); ++i) {
    if (std::abs(window_box_->itemData(i).toDouble() - window_s_) < 1e-9) best = i;
  }
  if (best >= 0 && best != window_box_->currentIndex()) {
    const QSignalBlocker block(window_box_);
    window_box_->setCurrentIndex(best);
  }
  live_ = true;
  dirty_ = true;
}

void TelemetryPlot::resetZoom() {
  live_ = true;
  redraw();
}

void TelemetryPlot::setTimeRange(double from, double to) {
  if (!(to > from)) return;
  live_ = false;
  syncing_ = true;
  for (Group& g : groups_) {
    g.plot->setAxisScale(QwtPlot::xBottom, from, to);
    g.plot->replot();
  }
  syncing_ = false;
  redraw();
}

void TelemetryPlot::onUserRange(int group) {
  if (syncing_ || group < 0 || group >= plotCount()) return;
  const QwtInterval x = groups_[group].plot->axisInterval(QwtPlot::xBottom);
  setTimeRange(x.minValue(), x.maxValue());
}

double TelemetryPlot::shown(int i, double v) const {
  if (!normalized_) return v;
  const double span = specs_[i].max - specs_[i].min;
  return span > 0.0 ? (v - specs_[i].min) / span : v;
}

std::pair<double, double> TelemetryPlot::liveRange() const {
  if (ring_.size() == 0) return {0.0, std::min(window_s_, 30.0)};
  const double last = ring_.time(ring_.size() - 1);
  return {std::max(ring_.time(0), last - window_s_), last};
}

void TelemetryPlot::onTick() {
  if (dirty_ && !paused_ && isVisible()) redraw();
}

void TelemetryPlot::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  reflow();
  if (dirty_ && !paused_) redraw();
}

void TelemetryPlot::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  reflow();
}

bool TelemetryPlot::eventFilter(QObject* watched, QEvent* event) {
  if (watched == scroll_->viewport() && event->type() == QEvent::Resize) reflow();
  if (event->type() == QEvent::MouseButtonDblClick) resetZoom();  // on a plot's canvas
  return QWidget::eventFilter(watched, event);
}

void TelemetryPlot::redraw() {
  const bool live = live_;
  const auto [from, to] = liveRange();
  // Live: the window only. Panned or zoomed: everything held, so that panning shows it.
  const double keep_from = live ? from : -INFINITY;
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
  syncing_ = true;
  for (Group& g : groups_) {
    if (live) {
      g.plot->setAxisScale(QwtPlot::xBottom, from, to > from ? to : from + 1.0);
      if (normalized_)
        g.plot->setAxisScale(QwtPlot::yLeft, -0.05, 1.05);
      else
        g.plot->setAxisAutoScale(QwtPlot::yLeft, true);
    }
    if (g.plot->isVisible() || !isVisible()) g.plot->replot();
  }
  syncing_ = false;
  dirty_ = false;
  ++redraws_;
}

QString TelemetryPlot::readoutAt(int group, double t) const {
  if (group < 0 || group >= plotCount() || ring_.size() == 0) return {};
  // The nearest held sample (times are increasing).
  size_t lo = 0, hi = ring_.size() - 1;
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (ring_.time(mid) < t)
      lo = mid + 1;
    else
      hi = mid;
  }
  size_t i = lo;
  if (i > 0 && std::abs(ring_.time(i - 1) - t) < std::abs(ring_.time(i) - t)) i = i - 1;
  QStringList lines;
  lines << tr("t = %1 s").arg(ring_.time(i), 0, 'f', 2);
  for (int s : groups_[group].series) {
    if (!visible_[s]) continue;
    const double v = ring_.value(i, s);
    const QString unit = specs_[s].unit.empty() ? QString() : " " + unitLabel(specs_[s].unit);
    lines << QStringLiteral("%1: %2%3")
                 .arg(QString::fromStdString(specs_[s].name),
                      std::isfinite(v) ? QString::number(v, 'g', 4) : tr("–"), unit);
  }
  return lines.join('\n');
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
  for (size_t i = 0; i < ring_.size(); ++i) {
    out << ring_.time(i);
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
  // Each plot at a readable size, stacked; the renderer draws the legend items, the axis
  // titles and the scales (offscreen, whether the plots are shown or not).
  std::vector<QwtPlot*> plots;
  for (const Group& g : groups_) {
    if (std::any_of(g.series.begin(), g.series.end(), [this](int s) { return visible_[s]; }))
      plots.push_back(g.plot);
  }
  if (plots.empty()) {
    if (error) *error = tr("Nothing to export: no series shown");
    return false;
  }
  const QSizeF cell(900, 280);
  const qreal scale = 2.0;
  QImage image((QSizeF(cell.width(), cell.height() * plots.size()) * scale).toSize(),
               QImage::Format_ARGB32);
  image.setDevicePixelRatio(scale);
  image.fill(Qt::white);
  QwtPlotRenderer renderer;
  renderer.setDiscardFlag(QwtPlotRenderer::DiscardBackground, false);
  renderer.setDiscardFlag(QwtPlotRenderer::DiscardCanvasFrame, false);
  QPainter painter(&image);
  for (size_t i = 0; i < plots.size(); ++i) {
    renderer.render(plots[i], &painter, QRectF(QPointF(0, cell.height() * i), cell));
  }
  painter.end();
  if (!image.save(file, "PNG")) {
    if (error) *error = tr("Cannot write %1").arg(file);
    return false;
  }
  return true;
}

void TelemetryPlot::onExportCsv() {
  const QString file =
      QFileDialog::getSaveFileName(this, tr("Export held history"), {}, tr("CSV (*.csv)"));
  if (file.isEmpty()) return;
  QString error;
  if (!exportCsv(file, &error)) QMessageBox::warning(this, tr("Export CSV"), error);
}

void TelemetryPlot::onExportPng() {
  const QString file =
      QFileDialog::getSaveFileName(this, tr("Export plots"), {}, tr("PNG (*.png)"));
  if (file.isEmpty()) return;
  QString error;
  if (!exportPng(file, &error)) QMessageBox::warning(this, tr("Export PNG"), error);
}

}  // namespace ebba::widgets
