// The figures of `ebba experiment`: grouped box plots and line charts (ExperimentChart), painted
// with Qt Gui on a QImage, offscreen, so that `ebba` needs no display. Qt rather than a plotting
// library: it is already a dependency (the station), paints headless with the offscreen
// platform, and Debian's Qwt would add a second widget stack for a few boxes and lines.
#include "app/cli/cmd_experiment_chart.h"

#include <QColor>
#include <QFont>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <QPolygonF>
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

namespace {

constexpr int kLeft = 80, kRight = 80, kTop = 60, kPanelH = 600;

// The panel's height: a box chart leaves room under the plot for its slanted category names.
int bottomOf(const ExperimentChart& c) {
  return c.kind == ExperimentChart::Kind::Box ? 150 : 60;
}

int widthOf(const ExperimentChart& c) {
  if (c.kind == ExperimentChart::Kind::Line) return 900;
  const size_t nc = c.categories.size(), ns = c.series.size();
  return std::max(720, kLeft + kRight + static_cast<int>(nc * std::max<size_t>(ns, 1)) * 26 +
                           static_cast<int>(nc) * 16);
}

struct Frame {
  QRectF plot;
  double y_min = 0.0, y_span = 1.0;
  double yOf(double v, double y_max) const {
    return plot.top() + plot.height() * (1.0 - (std::clamp(v, y_min, y_max) - y_min) / y_span);
  }
};

// Title, legend (one swatch per series or line), the y grid with its numbers, the axes and their
// labels, in the panel at `origin_y`.
Frame drawFrame(QPainter& p, const ExperimentChart& c, int width, int origin_y, const QFont& font) {
  Frame f;
  const int bottom = bottomOf(c);
  f.plot = QRectF(kLeft, origin_y + kTop, width - kLeft - kRight, kPanelH - kTop - bottom);
  f.y_min = c.y_min;
  f.y_span = c.y_max > c.y_min ? c.y_max - c.y_min : 1.0;
  QFont title = font;
  title.setPixelSize(15);
  title.setBold(true);
  p.setFont(title);
  p.setPen(Qt::black);
  p.drawText(QRectF(kLeft, origin_y + 6, f.plot.width(), 24), Qt::AlignLeft | Qt::AlignVCenter,
             QString::fromStdString(c.title));
  p.setFont(font);
  std::vector<std::string> names;
  for (const auto& s : c.series) names.push_back(s.name);
  for (const auto& l : c.lines) names.push_back(l.name);
  double lx = kLeft;
  for (size_t s = 0; s < names.size(); ++s) {
    const ExperimentChart::Line* line =
        s >= c.series.size() ? &c.lines[s - c.series.size()] : nullptr;
    const QColor col = seriesColor(line && line->color >= 0 ? static_cast<size_t>(line->color) : s);
    if (line && line->dashed) {
      p.setPen(QPen(col, 2, Qt::DashLine));
      p.drawLine(QPointF(lx, origin_y + 42), QPointF(lx + 12, origin_y + 42));
    } else {
      p.fillRect(QRectF(lx, origin_y + 36, 12, 12), col);
    }
    const QString name = QString::fromStdString(names[s]);
    p.setPen(Qt::black);
    p.drawText(QRectF(lx + 16, origin_y + 32, 300, 20), Qt::AlignLeft | Qt::AlignVCenter, name);
    lx += 28 + p.fontMetrics().horizontalAdvance(name);
  }
  if (c.kind == ExperimentChart::Kind::Box) {
    p.drawText(QRectF(lx + 10, origin_y + 32, width - lx - 10 - kRight, 20),
               Qt::AlignLeft | Qt::AlignVCenter,
               "box: quartiles, whiskers: min - max, bar: median, dots: runs");
  }
  for (int k = 0; k <= 5; ++k) {
    const double v = c.y_min + f.y_span * k / 5.0;
    const double y = f.yOf(v, c.y_max);
    p.setPen(QColor(225, 225, 225));
    p.drawLine(QPointF(f.plot.left(), y), QPointF(f.plot.right(), y));
    p.setPen(Qt::black);
    p.drawText(QRectF(0, y - 8, kLeft - 8, 16), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(v, 'g', 4));
  }
  p.save();
  p.translate(16, f.plot.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-f.plot.height() / 2, -10, f.plot.height(), 20), Qt::AlignCenter,
             QString::fromStdString(c.y_label));
  p.restore();
  p.drawLine(f.plot.topLeft(), f.plot.bottomLeft());
  p.drawLine(f.plot.bottomLeft(), f.plot.bottomRight());
  p.drawText(QRectF(kLeft, origin_y + kPanelH - 24, f.plot.width(), 20), Qt::AlignCenter,
             QString::fromStdString(c.x_label));
  return f;
}

void drawBoxes(QPainter& p, const ExperimentChart& c, const Frame& f) {
  const size_t nc = c.categories.size(), ns = c.series.size();
  const double groupW = nc ? f.plot.width() / static_cast<double>(nc) : f.plot.width();
  const double boxW = std::min(22.0, 0.8 * groupW / static_cast<double>(std::max<size_t>(ns, 1)));
  auto yOf = [&](double v) { return f.yOf(v, c.y_max); };
  for (size_t ci = 0; ci < nc; ++ci) {
    const double g0 = f.plot.left() + groupW * static_cast<double>(ci);
    if (ci > 0) {
      p.setPen(QPen(QColor(200, 200, 200), 1, Qt::DashLine));
      p.drawLine(QPointF(g0, f.plot.top()), QPointF(g0, f.plot.bottom()));
    }
    const double x0 = g0 + 0.5 * groupW - 0.5 * boxW * static_cast<double>(ns);
    for (size_t s = 0; s < ns; ++s) {
      if (ci >= c.series[s].values.size()) continue;
      std::vector<double> v;
      for (double x : c.series[s].values[ci]) {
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
    p.translate(g0 + 0.5 * groupW - 4, f.plot.bottom() + 8);
    p.rotate(50);
    p.setPen(Qt::black);
    p.drawText(QPointF(0, 0), QString::fromStdString(c.categories[ci]));
    p.restore();
  }
  if (nc == 0) p.drawText(f.plot, Qt::AlignCenter, "no finished run");
}

void drawLines(QPainter& p, const ExperimentChart& c, const Frame& f) {
  double x0 = c.x_min, x1 = c.x_max;
  if (!(x1 > x0)) {
    x0 = 1e300;
    x1 = -1e300;
    for (const auto& l : c.lines) {
      for (double x : l.x) {
        if (!std::isfinite(x)) continue;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
      }
    }
    if (!(x1 > x0)) {
      x0 = 0.0;
      x1 = 1.0;
    }
  }
  auto xOf = [&](double x) { return f.plot.left() + f.plot.width() * (x - x0) / (x1 - x0); };
  auto yOf = [&](double v) { return f.yOf(v, c.y_max); };
  // Ticks at round numbers (1, 2, 2.5 or 5 x 10^k apart), at most about 8.
  p.setPen(Qt::black);
  const double raw = (x1 - x0) / 6.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * mag;
  for (double m : {1.0, 2.0, 2.5, 5.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  for (double x = std::ceil(x0 / step - 1e-9) * step; x <= x1 + 1e-9 * step; x += step) {
    p.drawText(QRectF(xOf(x) - 40, f.plot.bottom() + 4, 80, 16), Qt::AlignCenter,
               QString::number(x, 'g', 4));
  }
  p.save();
  p.setClipRect(f.plot.adjusted(0, -2, 0, 2));
  for (size_t i = 0; i < c.lines.size(); ++i) {
    const auto& l = c.lines[i];
    const QColor col =
        seriesColor(l.color >= 0 ? static_cast<size_t>(l.color) : c.series.size() + i);
    if (l.lo.size() == l.x.size() && l.hi.size() == l.x.size() && !l.x.empty()) {
      QPolygonF band;
      for (size_t k = 0; k < l.x.size(); ++k) band << QPointF(xOf(l.x[k]), yOf(l.hi[k]));
      for (size_t k = l.x.size(); k-- > 0;) band << QPointF(xOf(l.x[k]), yOf(l.lo[k]));
      QColor fill = col;
      fill.setAlpha(50);
      p.setPen(Qt::NoPen);
      p.setBrush(fill);
      p.drawPolygon(band);
      p.setBrush(Qt::NoBrush);
    }
    QPolygonF line;
    for (size_t k = 0; k < l.x.size() && k < l.y.size(); ++k) {
      if (std::isfinite(l.x[k]) && std::isfinite(l.y[k])) line << QPointF(xOf(l.x[k]), yOf(l.y[k]));
    }
    p.setPen(QPen(col, 2, l.dashed ? Qt::DashLine : Qt::SolidLine));
    p.drawPolyline(line);
    if (line.size() <= 30) {
      p.setBrush(col);
      for (const QPointF& pt : line) p.drawEllipse(pt, 2.5, 2.5);
      p.setBrush(Qt::NoBrush);
    }
  }
  p.restore();
  if (c.lines.empty()) p.drawText(f.plot, Qt::AlignCenter, "no finished run");
}

}  // namespace

bool renderChart(const std::vector<const ExperimentChart*>& panels, const std::string& path,
                 std::string* error) {
  ensureChartApplication();
  int width = 0;
  for (const ExperimentChart* c : panels) width = std::max(width, widthOf(*c));
  const int height = kPanelH * static_cast<int>(std::max<size_t>(panels.size(), 1));
  QImage img(std::max(width, 720), height, QImage::Format_RGB32);
  img.fill(Qt::white);
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  QFont font("DejaVu Sans");
  font.setPixelSize(12);
  for (size_t i = 0; i < panels.size(); ++i) {
    const ExperimentChart& c = *panels[i];
    const Frame f = drawFrame(p, c, img.width(), static_cast<int>(i) * kPanelH, font);
    if (c.kind == ExperimentChart::Kind::Box) {
      drawBoxes(p, c, f);
    } else {
      drawLines(p, c, f);
    }
  }
  p.end();
  if (!img.save(QString::fromStdString(path), "PNG")) {
    if (error) *error = "cannot write the PNG";
    return false;
  }
  return true;
}

bool renderBoxChart(const ExperimentChart& chart, const std::string& path, std::string* error) {
  return renderChart({&chart}, path, error);
}

}  // namespace ebba::app
