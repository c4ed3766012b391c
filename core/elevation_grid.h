// ElevationGrid: terrain heights in square patches over a rectangle in the robot's heading
// frame, the input of the state-context estimation (thesis 3.5, 8 cm patches). The simulator
// samples its terrain into one (sim::Terrain::sample) and the adaptation layer reads the context
// from one (adaptation::estimateContext), so the type lives below both.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace ebba {

// Rows run along the frame's x axis (forward, row 0 at the rear edge), columns along its y axis
// (left, column 0 at the right edge). The frame is centred at `origin` (world x, y) and rotated
// by `yaw` (rad) about the gravity axis (no roll or pitch: heights are along gravity). Heights
// are world z (m); NaN marks an unknown patch (e.g. not seen by a map).
struct ElevationGrid {
  int rows = 0;
  int cols = 0;
  double patch = 0.08;                               // edge length of a square patch (m)
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // world x, y of the grid centre
  double yaw = 0.0;             // rad, frame x axis = (cos yaw, sin yaw) in the world
  std::vector<double> heights;  // rows * cols, row-major: heights[r * cols + c]

  bool valid() const {
    return rows > 0 && cols > 0 && patch > 0.0 &&
           heights.size() == static_cast<size_t>(rows) * static_cast<size_t>(cols);
  }
  double at(int r, int c) const { return heights[static_cast<size_t>(r) * cols + c]; }
  double& at(int r, int c) { return heights[static_cast<size_t>(r) * cols + c]; }

  // Centre of patch (r, c) in the heading frame (x forward, y left, origin at the grid centre).
  Eigen::Vector2d localCentre(int r, int c) const {
    return {(r + 0.5 - 0.5 * rows) * patch, (c + 0.5 - 0.5 * cols) * patch};
  }
  // Centre of patch (r, c) in world x, y.
  Eigen::Vector2d worldCentre(int r, int c) const {
    const Eigen::Vector2d l = localCentre(r, c);
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    return origin + Eigen::Vector2d(cy * l.x() - sy * l.y(), sy * l.x() + cy * l.y());
  }
};

}  // namespace ebba
