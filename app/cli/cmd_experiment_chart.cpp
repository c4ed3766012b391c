#include "app/cli/cmd_experiment_chart.h"

#include <QColor>
#include <QFont>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <QString>

#include <algorithm>
#include <clocale>
#include <cstdio>
#include <map>
#include <memory>
#include <vector>

namespace ebba::app {
namespace {}  // namespace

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

QColor kindColor(const std::string& kind) {
  if (kind == "default") return QColor(110, 110, 110);
  if (kind == "preset") return QColor(31, 119, 180);
  if (kind == "library") return QColor(44, 160, 44);
  if (kind == "cbr") return QColor(214, 39, 40);
  return QColor(148, 103, 189);  // model
}

struct Column {
  std::string kind, name;
  std::vector<double> overall;
};

}  // namespace

bool renderExperimentChart(const nlohmann::json& summary, const std::string& path,
                           std::string* error) {
  ensureChartApplication();
  // Columns in the order of the runs (kinds in the order default, preset, library, cbr, model).
  std::vector<Column> cols;
  for (const auto& r : summary.at("runs")) {
    const std::string name = r.at("name").get<std::string>();
    const std::string kind = r.at("kind").get<std::string>();
    auto it = std::find_if(cols.begin(), cols.end(),
                           [&](const Column& c) { return c.name == name && c.kind == kind; });
    if (it == cols.end()) {
      cols.push_back({kind, name, {}});
      it = cols.end() - 1;
    }
    it->overall.push_back(r.at("scores").at("overall").get<double>());
  }
  const int W = std::max(640, 160 + 70 * static_cast<int>(cols.size()));
  const int H = 560;
  const int left = 70, right = 20, top = 50, bottom = 170;
  QImage img(W, H, QImage::Format_RGB32);
  img.fill(Qt::white);
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  QFont font("DejaVu Sans");
  font.setPixelSize(12);
  p.setFont(font);
  const double plotW = W - left - right, plotH = H - top - bottom;
  auto yOf = [&](double v) { return top + plotH * (1.0 - std::clamp(v, 0.0, 100.0) / 100.0); };

  QFont title = font;
  title.setPixelSize(15);
  title.setBold(true);
  p.setFont(title);
  p.setPen(Qt::black);
  p.drawText(QRectF(left, 8, plotW, 30), Qt::AlignLeft | Qt::AlignVCenter,
             QString::fromStdString(
                 "Overall score per run: " + summary.at("robot").get<std::string>() + " on " +
                 summary.at("track").get<std::string>() + " (dots: seeds, bar: median)"));
  p.setFont(font);
  for (int v = 0; v <= 100; v += 20) {
    const double y = yOf(v);
    p.setPen(QColor(225, 225, 225));
    p.drawLine(QPointF(left, y), QPointF(W - right, y));
    p.setPen(Qt::black);
    p.drawText(QRectF(0, y - 8, left - 8, 16), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(v) + " %");
  }
  p.setPen(Qt::black);
  p.drawLine(QPointF(left, top), QPointF(left, top + plotH));
  p.drawLine(QPointF(left, top + plotH), QPointF(W - right, top + plotH));

  const double colW = cols.empty() ? plotW : plotW / static_cast<double>(cols.size());
  std::string prevKind;
  for (size_t i = 0; i < cols.size(); ++i) {
    const Column& c = cols[i];
    const double x0 = left + colW * static_cast<double>(i), xc = x0 + colW / 2;
    const QColor color = kindColor(c.kind);
    if (c.kind != prevKind) {  // a kind's group starts: a separator and its name
      if (i > 0) {
        p.setPen(QPen(QColor(160, 160, 160), 1, Qt::DashLine));
        p.drawLine(QPointF(x0, top), QPointF(x0, top + plotH));
      }
      p.setPen(color);
      p.drawText(QRectF(x0 + 3, top + 2, 200, 16), Qt::AlignLeft | Qt::AlignVCenter,
                 QString::fromStdString(c.kind));
      prevKind = c.kind;
    }
    std::vector<double> v = c.overall;
    std::sort(v.begin(), v.end());
    const double med =
        v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    p.setPen(QPen(color, 3));
    p.drawLine(QPointF(xc - colW * 0.3, yOf(med)), QPointF(xc + colW * 0.3, yOf(med)));
    p.setPen(QPen(color.darker(130), 1));
    p.setBrush(color);
    for (size_t k = 0; k < c.overall.size(); ++k) {
      // Seeds side by side, so equal scores stay visible.
      const double dx = c.overall.size() > 1
                            ? (static_cast<double>(k) / (c.overall.size() - 1) - 0.5) * colW * 0.4
                            : 0.0;
      p.drawEllipse(QPointF(xc + dx, yOf(c.overall[k])), 4, 4);
    }
    p.setBrush(Qt::NoBrush);
    p.save();
    p.translate(xc + 4, top + plotH + 8);
    p.rotate(60);
    p.setPen(Qt::black);
    p.drawText(QPointF(0, 0), QString::fromStdString(c.name));
    p.restore();
  }
  if (cols.empty()) {
    p.drawText(QRectF(left, top, plotW, plotH), Qt::AlignCenter, "no finished run");
  }
  p.end();
  if (!img.save(QString::fromStdString(path), "PNG")) {
    if (error) *error = "cannot write the PNG";
    return false;
  }
  return true;
}

}  // namespace ebba::app
