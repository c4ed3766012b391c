// ModelSlicePlot: a one-dimensional slice through a learned performance model (thesis 3.7, the
// SOGP regression): the predicted mean as a line over an uncertainty band, plus the observed
// experiences near the slice. Draws the vectors it is given.
#pragma once

#include <qwt_plot.h>
#include <QString>
#include <vector>

class QwtPlotCurve;
class QwtPlotIntervalCurve;

namespace ebba::widgets {

class ModelSlicePlot : public QwtPlot {
  Q_OBJECT
 public:
  explicit ModelSlicePlot(QWidget* parent = nullptr);

  // x, mean and sigma of equal length (shorter vectors are truncated to the shortest); the
  // band is mean +- band_sigmas * sigma.
  void setSlice(const QString& x_label, const QString& y_label, const std::vector<double>& x,
                const std::vector<double>& mean, const std::vector<double>& sigma,
                double band_sigmas = 2.0);
  // Observed experiences (drawn as dots); empty to hide.
  void setObservations(const std::vector<double>& x, const std::vector<double>& y);
  void clearSlice();
  int sliceSize() const;

 private:
  QwtPlotCurve* mean_ = nullptr;
  QwtPlotIntervalCurve* band_ = nullptr;
  QwtPlotCurve* points_ = nullptr;
};

}  // namespace ebba::widgets
