// The figure of an experiment, render-neutral: the front end paints it (app/cli, Qt offscreen).
#pragma once

#include <string>
#include <vector>

namespace ebba::app {

// One panel of a figure. Box: one group per category (x axis), one box per series within it
// (its quartiles, whiskers to min and max, the median as a bar, every value as a dot), as the
// thesis' figs 5.4, 5.6, 5.7. Line: curves over a numeric x axis, each optionally with a band
// (min .. max over repetitions, as figs 5.5, 5.8, 7.4) and dashed (a command, a reference).
struct ExperimentChart {
  enum class Kind { Box, Line };
  Kind kind = Kind::Box;
  std::string title, y_label, x_label;
  double y_min = 0.0, y_max = 100.0;

  // Box
  std::vector<std::string> categories;
  struct Series {
    std::string name;
    std::vector<std::vector<double>> values;  // per category
  };
  std::vector<Series> series;

  // Line
  struct Line {
    std::string name;
    std::vector<double> x, y;
    std::vector<double> lo, hi;  // empty, or the band at each x
    bool dashed = false;
    int color = -1;  // the palette's entry, the same in every panel; -1: by position
  };
  std::vector<Line> lines;
  double x_min = 0.0, x_max = 0.0;  // equal: the data's range
};

}  // namespace ebba::app
