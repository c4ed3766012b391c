// The figure of an experiment, render-neutral: the front end paints it (app/cli, Qt offscreen).
#pragma once

#include <string>
#include <vector>

namespace ebba::app {

// A figure of box plots: one group per category (x axis), one box per series within it (its
// quartiles, whiskers to min and max, the median as a bar, every value as a dot).
struct ExperimentChart {
  std::string title, y_label, x_label;
  double y_min = 0.0, y_max = 100.0;
  std::vector<std::string> categories;
  struct Series {
    std::string name;
    std::vector<std::vector<double>> values;  // per category
  };
  std::vector<Series> series;
};

}  // namespace ebba::app
