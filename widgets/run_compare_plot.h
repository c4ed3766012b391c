// RunComparePlot: two runs' score traces in one plot (the station's run comparison), against
// the path covered or the time since each run's start: one curve per run with its failures
// marked, the legend inside, a hover readout of both runs at the mouse, and a line saying how B
// fared against A (given by the caller, one per score).
#pragma once

#include <QStringList>
#include <QWidget>
#include <array>

#include "widgets/score_board.h"

class QComboBox;
class QLabel;
class QwtPlot;
class QwtPlotCurve;

namespace ebba::widgets {

class RunComparePlot : public QWidget {
  Q_OBJECT
 public:
  enum class Score { Overall = 0, Accuracy, Efficiency, Stability };
  enum class Axis { Path = 0, Time };

  explicit RunComparePlot(QWidget* parent = nullptr);

  // `leads`: one line per Score (may be empty).
  void setRuns(const RunRecord& a, const RunRecord& b, const QStringList& leads = {});
  void setScore(Score s);
  Score score() const { return score_; }
  void setAxis(Axis a);
  Axis axis() const { return axis_; }

  QwtPlot* plot() const { return plot_; }
  // Run 0 (A) or 1 (B): its curve, and the curve of its failures (one point where each occurred).
  QwtPlotCurve* curve(int run) const { return curves_[run]; }
  QwtPlotCurve* failureMarks(int run) const { return failures_[run]; }
  QString leadText() const;
  // The readout at x (metres or seconds, as the axis): each run's score at its nearest point.
  QString readoutAt(double x) const;
  bool exportPng(const QString& file, QString* error = nullptr) const;

 signals:
  void closed();

 private:
  void rebuild();
  double xOf(const RunTraceSample& p) const;
  static double valueOf(const RunTraceSample& p, Score s);

  std::array<RunRecord, 2> runs_;
  QStringList leads_;
  Score score_ = Score::Overall;
  Axis axis_ = Axis::Path;
  QwtPlot* plot_ = nullptr;
  std::array<QwtPlotCurve*, 2> curves_{};
  std::array<QwtPlotCurve*, 2> failures_{};
  QComboBox* score_box_ = nullptr;
  QComboBox* axis_box_ = nullptr;
  QLabel* lead_ = nullptr;
};

}  // namespace ebba::widgets
