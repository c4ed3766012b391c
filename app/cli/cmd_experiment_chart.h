// The charts of `ebba experiment`, rendered headless into PNGs (Qt Gui, offscreen): the one of
// `ebba experiment fixed-vs-adaptive` (the overall score of every run, a dot per seed and a bar
// at the median, grouped by kind) and the box plots of `ebba experiment run NAME`.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "app/station/experiments.h"

namespace ebba::app {

// Renders `summary` (summary.json) into `path` as a PNG; false with `error` set if it fails.
bool renderExperimentChart(const nlohmann::json& summary, const std::string& path,
                           std::string* error);

// The figure of `ebba experiment run NAME` (grouped box plots) into `path` as a PNG.
bool renderBoxChart(const ExperimentChart& chart, const std::string& path, std::string* error);

// The process's one Qt application on the offscreen platform (made on first use, after every
// worker process has ended: no fork follows).
void ensureChartApplication();

}  // namespace ebba::app
