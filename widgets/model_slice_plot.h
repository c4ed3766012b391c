// ModelSlicePlot: a one-dimensional slice through a learned performance model (thesis 3.7, the
// SOGP regression): the predicted mean as a line over an uncertainty band, plus the observed
// experiences near the slice, with selectors for the behavior parameter on x and the performance
// feature on y (the caller computes the slice it asks for). Draws the vectors it is given.
#pragma once

#include <qwt_plot.h>
#include <QString>
#include <vector>

#include "widgets/widget_types.h"

class QComboBox;
class QLabel;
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
  int observationCount() const;

  // The choices of the selectors: behavior parameters (x) and performance features (y), with
  // the index selected at first. Display only (no signal).
  void setParameters(const std::vector<FeatureSpec>& parameters, int current = 0);
  void setFeatures(const std::vector<FeatureSpec>& features, int current = 0);
  // Selects without emitting; out-of-range indices are ignored.
  void setSelection(int parameter, int feature);
  // Indices into the lists given (-1: none given).
  int parameter() const;
  int feature() const;
  QComboBox* parameterCombo() const { return parameter_; }
  QComboBox* featureCombo() const { return feature_; }

 signals:
  // The operator chose another parameter or feature: the caller computes that slice.
  void selectionChanged(int parameter, int feature);
  void parameterChanged(int parameter);
  void featureChanged(int feature);

 public:
  // Larger than a plain QwtPlot: the slice is read, not glanced at.
  QSize sizeHint() const override { return {440, 320}; }

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void placeSelectors();

  QWidget* selectors_ = nullptr;
  QComboBox* parameter_ = nullptr;
  QComboBox* feature_ = nullptr;
  QLabel* hint_ = nullptr;
  QwtPlotCurve* mean_ = nullptr;
  QwtPlotIntervalCurve* band_ = nullptr;
  QwtPlotCurve* points_ = nullptr;
};

}  // namespace ebba::widgets
