// The convex hull of points seen from above (their x and y): the support polygon of the feet in
// contact, drawn by the simulator's snapshot (sim/) and scored by the stability margins of thesis
// 3.4 (adaptation/SupportPolygon). One implementation for both.
#pragma once

#include <algorithm>
#include <vector>

namespace ebba {

// Andrew's monotone chain on the x-y projection of `points` (any type with x() and y()): writes
// the indices of the counter-clockwise hull into `hull`, dropping points whose turn (cross
// product, m^2) is at most `eps` (collinear and coincident points). Fewer than three
// non-collinear points give a degenerate hull (one point, or the two ends of a segment).
// `order` and `hull` are the caller's buffers: no allocation once they have the capacity, so a
// hull built every control period does not allocate after warm-up.
template <typename Point>
void convexHullXY(const std::vector<Point>& points, double eps, std::vector<int>& order,
                  std::vector<int>& hull) {
  const int n = static_cast<int>(points.size());
  order.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  auto pt = [&](int i) -> const Point& { return points[static_cast<size_t>(i)]; };
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return pt(a).x() < pt(b).x() || (pt(a).x() == pt(b).x() && pt(a).y() < pt(b).y());
  });
  auto cross = [&](int o, int a, int b) {
    return (pt(a).x() - pt(o).x()) * (pt(b).y() - pt(o).y()) -
           (pt(a).y() - pt(o).y()) * (pt(b).x() - pt(o).x());
  };
  hull.resize(static_cast<size_t>(2 * n));
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], order[i]) <= eps) --k;
    hull[k++] = order[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], order[i]) <= eps) --k;
    hull[k++] = order[i];
  }
  if (n >= 2) --k;  // the last point repeats the first
  // Coincident points can leave two identical vertices of a "segment".
  if (k == 2) {
    const double dx = pt(hull[0]).x() - pt(hull[1]).x(), dy = pt(hull[0]).y() - pt(hull[1]).y();
    if (dx * dx + dy * dy <= eps) k = 1;
  }
  hull.resize(static_cast<size_t>(std::max(k, 0)));
}

}  // namespace ebba
