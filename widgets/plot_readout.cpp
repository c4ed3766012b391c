#include "widgets/plot_readout.h"

#include <qwt_picker_machine.h>
#include <qwt_plot.h>

#include <QColor>
#include <QPen>

namespace ebba::widgets {

PlotReadout::PlotReadout(QWidget* canvas, std::function<QString(double)> text)
    : QwtPlotPicker(QwtPlot::xBottom, QwtPlot::yLeft, QwtPicker::VLineRubberBand,
                    QwtPicker::AlwaysOn, canvas),
      text_(std::move(text)) {
  setStateMachine(new QwtPickerTrackerMachine);
  setRubberBandPen(QPen(QColor(80, 80, 80, 160), 1, Qt::DashLine));
  setTrackerPen(QColor("#202020"));
}

QwtText PlotReadout::trackerTextF(const QPointF& pos) const {
  QwtText t(text_(pos.x()));
  t.setRenderFlags(Qt::AlignLeft | Qt::AlignTop);
  t.setBackgroundBrush(QColor(255, 255, 255, 225));
  t.setBorderPen(QPen(QColor("#999999")));
  t.setBorderRadius(3);
  return t;
}

}  // namespace ebba::widgets
