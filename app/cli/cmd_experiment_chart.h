// The chart of `ebba experiment fixed-vs-adaptive`: the overall score of every run (a dot per
// seed, a bar at the median) grouped by kind, rendered headless into a PNG (Qt Gui, offscreen).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ebba::app {

// Renders `summary` (summary.json) into `path` as a PNG; false with `error` set if it fails.
bool renderExperimentChart(const nlohmann::json& summary, const std::string& path,
                           std::string* error);

}  // namespace ebba::app
