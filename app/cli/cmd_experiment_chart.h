// The figures of `ebba experiment` (box plots of an ExperimentChart), rendered headless into
// PNGs with Qt Gui on the offscreen platform.
#pragma once

#include <string>
#include <vector>

#include "app/station/experiment_chart.h"

namespace ebba::app {

// A figure of `ebba experiment`: its panels (box plots or line charts) one below the other into
// `path` as a PNG; false with `error` set if it cannot be written.
bool renderChart(const std::vector<const ExperimentChart*>& panels, const std::string& path,
                 std::string* error);
// One panel.
bool renderBoxChart(const ExperimentChart& chart, const std::string& path, std::string* error);

// The process's one Qt application on the offscreen platform (made on first use, after every
// worker process has ended: no fork follows).
void ensureChartApplication();

}  // namespace ebba::app
