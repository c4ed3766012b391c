// The figures of `ebba experiment`: grouped box plots (ExperimentChart), painted with Qt Gui on
// a QImage, offscreen, so that `ebba` needs no display. Qt rather than a plotting
// library: it is already a dependency (the station), paints headless with the offscreen
// platform, and Debian's Qwt would add a second widget stack for a few boxes and lines.
#include "app/cli/cmd_experiment_chart.h"

#include <QColor>
#include <QFont>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <QString>

#include <algorithm>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace ebba::app {

namespace {

// Colour-blind safe (Okabe-Ito), one per series.
QColor seriesColor(size_t i) {
  static const QColor c[] = {QColor(0, 114, 178),   QColor(230, 159, 0),  QColor(0, 158, 115),
                             QColor(204, 121, 167), QColor(86, 180, 233), QColor(213, 94, 0),
                             QColor(240, 228, 66),  QColor(0, 0, 0)};
  return c[i % 8];
}

double q(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

}  // namespace

// The one Qt application of the process, on the offscreen platform: `ebba` needs no display.
// Made on first use only (after the experiment's workers have all ended: no fork follows).
void ensureChartApplication() {
  if (QGuiApplication::instance()) return;
  qputenv("QT_QPA_PLATFORM", "offscreen");
  // Qt's notes about the desktop session (no XDG_RUNTIME_DIR under CI) are not the user's
  // business; its errors still are.
  qInstallMessageHandler([](QtMsgType type, const QMessageLogContext&, const QString& msg) {
    if (type == QtDebugMsg || type == QtInfoMsg || type == QtWarningMsg) return;
    std::fprintf(stderr, "ebba: chart: %s\n", msg.toLocal8Bit().constData());
  });
  static int argc = 1;
  static char name[] = "ebba";
  static char* argv[] = {name, nullptr};
  static std::unique_ptr<QGuiApplication> app = std::make_unique<QGuiApplication>(argc, argv);
  // QGuiApplication takes the user's locale for C's printf too; `ebba` prints '.' decimals.
  std::setlocale(LC_NUMERIC, "C");
}

bool renderBoxChart(const ExperimentChart& chart, const std::string& path, std::string* error) {
  ensureChartApplication();
  const size_t nc = chart.categories.size(), ns = chart.series.size();
  const int left = 80, right = 80, top = 60, bottom = 150;
  const int W = std::max(720, left + right + static_cast<int>(nc * std::max<size_t>(ns, 1)) * 26 +
                                  static_cast<int>(nc) * 16);
  const int H = 600;
  QImage img(W, H, QImage::Format_RGB32);
  img.fill(Qt::white);
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  QFont font("DejaVu Sans");
  font.setPixelSize(12);
  const double plotW = W - left - right, plotH = H - top - bottom;
  const double span = chart.y_max > chart.y_min ? chart.y_max - chart.y_min : 1.0;
  auto yOf = [&](double v) {
    return top + plotH * (1.0 - (std::clamp(v, chart.y_min, chart.y_max) - chart.y_min) / span);
  };

  QFont title = font;
  title.setPixelSize(15);
  title.setBold(true);
  p.setFont(title);
  p.setPen(Qt::black);
  p.drawText(QRectF(left, 6, plotW, 24), Qt::AlignLeft | Qt::AlignVCenter,
             QString::fromStdString(chart.title));
  p.setFont(font);
  // Legend: one swatch per series, in a row under the title.
  double lx = left;
  for (size_t s = 0; s < ns; ++s) {
    p.fillRect(QRectF(lx, 36, 12, 12), seriesColor(s));
    const QString name = QString::fromStdString(chart.series[s].name);
    p.setPen(Qt::black);
    p.drawText(QRectF(lx + 16, 32, 160, 20), Qt::AlignLeft | Qt::AlignVCenter, name);
    lx += 28 + p.fontMetrics().horizontalAdvance(name);
  }
  p.drawText(QRectF(lx + 10, 32, W - lx - 10 - right, 20), Qt::AlignLeft | Qt::AlignVCenter,
             "box: quartiles, whiskers: min - max, bar: median, dots: runs");
  // Grid and y axis.
  for (int k = 0; k <= 5; ++k) {
    const double v = chart.y_min + span * k / 5.0;
    const double y = yOf(v);
    p.setPen(QColor(225, 225, 225));
    p.drawLine(QPointF(left, y), QPointF(W - right, y));
    p.setPen(Qt::black);
    p.drawText(QRectF(0, y - 8, left - 8, 16), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(v, 'g', 4));
  }
  p.save();
  p.translate(16, top + plotH / 2);
  p.rotate(-90);
  p.drawText(QRectF(-plotH / 2, -10, plotH, 20), Qt::AlignCenter,
             QString::fromStdString(chart.y_label));
  p.restore();
  p.drawLine(QPointF(left, top), QPointF(left, top + plotH));
  p.drawLine(QPointF(left, top + plotH), QPointF(W - right, top + plotH));
  p.drawText(QRectF(left, H - 24, plotW, 20), Qt::AlignCenter,
             QString::fromStdString(chart.x_label));

  const double groupW = nc ? plotW / static_cast<double>(nc) : plotW;
  const double boxW = std::min(22.0, 0.8 * groupW / static_cast<double>(std::max<size_t>(ns, 1)));
  for (size_t c = 0; c < nc; ++c) {
    const double g0 = left + groupW * static_cast<double>(c);
    if (c > 0) {
      p.setPen(QPen(QColor(200, 200, 200), 1, Qt::DashLine));
      p.drawLine(QPointF(g0, top), QPointF(g0, top + plotH));
    }
    const double x0 = g0 + 0.5 * groupW - 0.5 * boxW * static_cast<double>(ns);
    for (size_t s = 0; s < ns; ++s) {
      if (c >= chart.series[s].values.size()) continue;
      std::vector<double> v;
      for (double x : chart.series[s].values[c]) {
        if (std::isfinite(x)) v.push_back(x);
      }
      if (v.empty()) continue;
      const QColor col = seriesColor(s);
      const double xc = x0 + boxW * (static_cast<double>(s) + 0.5);
      const double q1 = yOf(q(v, 0.25)), q3 = yOf(q(v, 0.75)), md = yOf(q(v, 0.5));
      p.setPen(QPen(col.darker(140), 1));
      p.drawLine(QPointF(xc, yOf(q(v, 0.0))), QPointF(xc, q1));
      p.drawLine(QPointF(xc, q3), QPointF(xc, yOf(q(v, 1.0))));
      QColor fill = col;
      fill.setAlpha(90);
      p.setBrush(fill);
      p.drawRect(QRectF(xc - 0.4 * boxW, q3, 0.8 * boxW, std::max(1.0, q1 - q3)));
      p.setBrush(Qt::NoBrush);
      p.setPen(QPen(col.darker(160), 2.5));
      p.drawLine(QPointF(xc - 0.45 * boxW, md), QPointF(xc + 0.45 * boxW, md));
      p.setPen(QPen(col.darker(160), 1));
      p.setBrush(col);
      for (size_t k = 0; k < v.size(); ++k) {
        const double dx =
            v.size() > 1 ? (static_cast<double>(k) / (v.size() - 1) - 0.5) * 0.5 * boxW : 0.0;
        p.drawEllipse(QPointF(xc + dx, yOf(v[k])), 2.5, 2.5);
      }
      p.setBrush(Qt::NoBrush);
    }
    p.save();
    p.translate(g0 + 0.5 * groupW - 4, top + plotH + 8);
    p.rotate(50);
    p.setPen(Qt::black);
    p.drawText(QPointF(0, 0), QString::fromStdString(chart.categories[c]));
    p.restore();
  }
  if (nc == 0) p.drawText(QRectF(left, top, plotW, plotH), Qt::AlignCenter, "no finished run");
  p.end();
  if (!img.save(QString::fromStdString(path), "PNG")) {
    if (error) *error = "cannot write the PNG";
    return false;
  }
  return true;
}

}  // namespace ebba::app
