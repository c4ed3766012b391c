// PlotReadout: the hover readout of the station's Qwt plots (telemetry, run comparison): a
// dashed vertical line at the mouse and a box with the text the owner gives for that x.
#pragma once

#include <qwt_plot_picker.h>
#include <qwt_text.h>

#include <QString>
#include <functional>

namespace ebba::widgets {

class PlotReadout : public QwtPlotPicker {
 public:
  // `text(x)`: what to show at x (in the plot's bottom axis units).
  PlotReadout(QWidget* canvas, std::function<QString(double)> text);

 protected:
  QwtText trackerTextF(const QPointF& pos) const override;

 private:
  std::function<QString(double)> text_;
};

}  // namespace ebba::widgets
