// The figures of `ebba experiment` (box plots of an ExperimentChart), rendered headless into
// PNGs with Qt Gui on the offscreen platform.
#pragma once

#include <string>

#include "app/station/experiment_chart.h"

namespace ebba::app {

// A figure of `ebba experiment` (grouped box plots) into `path` as a PNG; false with `error`
// set if it cannot be written.
bool renderBoxChart(const ExperimentChart& chart, const std::string& path, std::string* error);

// The process's one Qt application on the offscreen platform (made on first use, after every
// worker process has ended: no fork follows).
void ensureChartApplication();

}  // namespace ebba::app
