#include "widgets/run_compare_plot.h"
#include "widgets/plot_readout.h"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>
#include <qwt_plot_magnifier.h>
#include <qwt_plot_panner.h>
#include <qwt_plot_renderer.h>
#include <qwt_symbol.h>
#include <qwt_text.h>

#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QImage>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <limits>

namespace ebba::widgets {

namespace {

// A and B in the telemetry's first two colours.
const char* const kRunColours[2] = {"#1f77b4", "#ff7f0e"};

// "A: autonomous case-based, demo, 2026-12-23 17:58" (the date to the minute, as the table).
QString runLabel(char which, const RunRecord& r) {
  return QStringLiteral("%1: %2, %3, %4")
      .arg(QChar(which))
      .arg(r.mode, r.operator_name, r.date.left(16).replace('T', ' '));
}
}  // namespace

RunComparePlot::RunComparePlot(QWidget* parent) : QWidget(parent) {
  setObjectName("runComparePlot");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(3);

  auto* bar = new QHBoxLayout;
  score_box_ = new QComboBox;
  score_box_->setObjectName("runCompareScore");
  score_box_->addItems({tr("Overall"), tr("Accuracy"), tr("Efficiency"), tr("Stability")});
  score_box_->setToolTip(tr("The score drawn for both runs"));
  axis_box_ = new QComboBox;
  axis_box_->setObjectName("runCompareAxis");
  axis_box_->addItems({tr("along the path [m]"), tr("over time [s]")});
  axis_box_->setToolTip(
      tr("Compare where the runs were (path covered) or when (time since each run's start)"));
  bar->addWidget(score_box_);
  bar->addWidget(axis_box_);
  bar->addStretch(1);
  auto* png = new QPushButton(tr("PNG…"));
  png->setAutoDefault(false);
  png->setObjectName("runComparePng");
  png->setToolTip(tr("Save the comparison as an image, with its legend and axes"));
  auto* close = new QPushButton(tr("Close"));
  close->setToolTip(tr("Back to the live scores"));
  close->setObjectName("runCompareClose");
  bar->addWidget(png);
  bar->addWidget(close);
  layout->addLayout(bar);

  plot_ = new QwtPlot;
  plot_->setObjectName("runCompareQwtPlot");
  auto* canvas = new QwtPlotCanvas;
  canvas->setPaintAttribute(QwtPlotCanvas::BackingStore, true);
  canvas->setFrameStyle(QFrame::Box | QFrame::Plain);
  canvas->setPalette(QColor("#fcfcfc"));
  plot_->setCanvas(canvas);
  plot_->setAutoReplot(false);
  QFont axis_font = font();
  axis_font.setPointSizeF(axis_font.pointSizeF() * 0.85);
  plot_->setAxisFont(QwtPlot::xBottom, axis_font);
  plot_->setAxisFont(QwtPlot::yLeft, axis_font);
  plot_->setAxisMaxMajor(QwtPlot::xBottom, 6);
  plot_->setMinimumSize(200, 200);
  auto* grid = new QwtPlotGrid;
  grid->setMajorPen(QColor("#dddddd"), 0, Qt::DotLine);
  grid->attach(plot_);
  for (int i = 0; i < 2; ++i) {
    curves_[i] = new QwtPlotCurve;
    curves_[i]->setPen(QColor(kRunColours[i]), 1.8);
    curves_[i]->setLegendAttribute(QwtPlotCurve::LegendShowLine, true);
    curves_[i]->attach(plot_);
    failures_[i] = new QwtPlotCurve(tr("failure"));
    failures_[i]->setStyle(QwtPlotCurve::NoCurve);
    failures_[i]->setSymbol(
        new QwtSymbol(QwtSymbol::XCross, QBrush(), QPen(QColor("#c9302c"), 2), QSize(9, 9)));
    failures_[i]->setItemAttribute(QwtPlotItem::Legend, false);  // rebuild: when there are any
    failures_[i]->setLegendAttribute(QwtPlotCurve::LegendShowSymbol, true);
    failures_[i]->attach(plot_);
  }
  // The legend below the canvas: the run labels are long and the curves use the whole height
  // (the renderer draws it into the PNG as well).
  auto* legend = new QwtLegend;
  legend->setFont(axis_font);
  legend->setMaxColumns(1);
  plot_->insertLegend(legend, QwtPlot::BottomLegend);
  new QwtPlotPanner(canvas);
  auto* magnifier = new QwtPlotMagnifier(canvas);
  magnifier->setWheelModifiers(Qt::ControlModifier);  // the plain wheel scrolls the panel
  new PlotReadout(canvas, [this](double x) { return readoutAt(x); });
  layout->addWidget(plot_, 1);

  lead_ = new QLabel;
  lead_->setObjectName("runCompareLead");
  lead_->setWordWrap(true);
  layout->addWidget(lead_);

  connect(score_box_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int i) { setScore(static_cast<Score>(i)); });
  connect(axis_box_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int i) { setAxis(static_cast<Axis>(i)); });
  connect(close, &QPushButton::clicked, this, &RunComparePlot::closed);
  connect(png, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getSaveFileName(this, tr("Save the comparison"),
                                                      "run_comparison.png", tr("PNG (*.png)"));
    if (file.isEmpty()) return;
    QString error;
    if (!exportPng(file, &error)) lead_->setText(error);
  });
}

void RunComparePlot::setRuns(const RunRecord& a, const RunRecord& b, const QStringList& leads) {
  runs_ = {a, b};
  leads_ = leads;
  rebuild();
}

void RunComparePlot::setScore(Score s) {
  score_ = s;
  if (score_box_->currentIndex() != static_cast<int>(s)) score_box_->setCurrentIndex(int(s));
  rebuild();
}

void RunComparePlot::setAxis(Axis a) {
  axis_ = a;
  if (axis_box_->currentIndex() != static_cast<int>(a)) axis_box_->setCurrentIndex(int(a));
  rebuild();
}

double RunComparePlot::xOf(const RunTraceSample& p) const {
  return axis_ == Axis::Path ? p.s_m : p.t_s;
}

double RunComparePlot::valueOf(const RunTraceSample& p, Score s) {
  switch (s) {
    case Score::Overall:
      return p.overall;
    case Score::Accuracy:
      return p.accuracy;
    case Score::Efficiency:
      return p.efficiency;
    case Score::Stability:
      return p.stability;
  }
  return p.overall;
}

void RunComparePlot::rebuild() {
  const char* letters = "AB";
  for (int i = 0; i < 2; ++i) {
    QVector<QPointF> line, marks;
    int failures = 0;
    for (const RunTraceSample& p : runs_[i].trace) {
      line.push_back({xOf(p), 100.0 * valueOf(p, score_)});
      if (p.failures > failures) marks.push_back(line.back());
      failures = p.failures;
    }
    curves_[i]->setSamples(line);
    curves_[i]->setTitle(runLabel(letters[i], runs_[i]));
    failures_[i]->setSamples(marks);
  }
  // One legend row for the failure marks of both runs, when there are any.
  const bool any = failures_[0]->dataSize() + failures_[1]->dataSize() > 0;
  failures_[0]->setItemAttribute(QwtPlotItem::Legend, any);
  QwtText x_title(axis_ == Axis::Path ? tr("path covered [m]") : tr("time since the start [s]"));
  QwtText y_title(score_box_->currentText() + tr(" [%]"));
  QFont f = font();
  f.setPointSizeF(f.pointSizeF() * 0.85);
  x_title.setFont(f);
  y_title.setFont(f);
  plot_->setAxisTitle(QwtPlot::xBottom, x_title);
  plot_->setAxisTitle(QwtPlot::yLeft, y_title);
  plot_->setAxisScale(QwtPlot::yLeft, 0.0, 100.0);
  plot_->setAxisAutoScale(QwtPlot::xBottom, true);
  plot_->replot();
  const int k = static_cast<int>(score_);
  lead_->setText(k < leads_.size() ? leads_[k] : QString());
}

QString RunComparePlot::leadText() const {
  return lead_->text();
}

QString RunComparePlot::readoutAt(double x) const {
  QString text = axis_ == Axis::Path ? tr("%1 m").arg(x, 0, 'f', 1) : tr("%1 s").arg(x, 0, 'f', 1);
  const char* letters = "AB";
  for (int i = 0; i < 2; ++i) {
    const auto& t = runs_[i].trace;
    if (t.empty()) continue;
    // The nearest point of the run (traces are ascending in s_m and in t_s).
    const RunTraceSample* best = &t.front();
    for (const RunTraceSample& p : t) {
      if (std::abs(xOf(p) - x) < std::abs(xOf(*best) - x)) best = &p;
    }
    if (x > xOf(t.back()) + 1.0 || x < xOf(t.front()) - 1.0) {
      text += tr("\n%1: –").arg(QChar(letters[i]));
      continue;
    }
    text += tr("\n%1: %2 %  (%3 s, %4 m, %5 failures)")
                .arg(QChar(letters[i]))
                .arg(100.0 * valueOf(*best, score_), 0, 'f', 1)
                .arg(best->t_s, 0, 'f', 1)
                .arg(best->s_m, 0, 'f', 1)
                .arg(best->failures);
  }
  return text;
}

bool RunComparePlot::exportPng(const QString& file, QString* error) const {
  const QSize size(900, 520);
  QImage image(size, QImage::Format_ARGB32);
  image.fill(Qt::white);
  {
    QPainter painter(&image);
    QwtPlotRenderer renderer;
    renderer.setDiscardFlag(QwtPlotRenderer::DiscardBackground, false);
    renderer.render(plot_, &painter, QRectF(0, 0, size.width(), size.height() - 40));
    painter.setPen(Qt::black);
    painter.drawText(QRectF(8, size.height() - 38, size.width() - 16, 36),
                     Qt::AlignLeft | Qt::AlignVCenter | Qt::TextWordWrap, lead_->text());
  }
  if (!image.save(file, "PNG")) {
    if (error) *error = tr("could not write %1").arg(file);
    return false;
  }
  return true;
}

}  // namespace ebba::widgets
