// SupportPolygon: the convex hull of the feet in contact and the two stability margins of thesis
// 3.4 (eq. 3.13) on it: the static stability margin and the force-angle stability margin (dsa).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace ebba::adaptation {

// Points are given in a gravity-aligned frame (z up, along -g). The hull is computed on their
// x-y projection (projection along gravity, as the ssm asks) but keeps the 3D contact points,
// because the tipping axes of the force-angle margin run through them. build() reuses its
// buffers, so a polygon kept across control periods does not allocate after warm-up.
class SupportPolygon {
 public:
  // Counter-clockwise hull (seen from above) of `points`; collinear and duplicate points are
  // dropped. Fewer than three non-collinear points give a degenerate hull (point or segment).
  void build(const std::vector<Eigen::Vector3d>& points);
  template <class It>
  void build(It first, It last) {
    points_.assign(first, last);
    buildHull();
  }

  // Hull vertices, counter-clockwise seen from above.
  int size() const { return static_cast<int>(hull_.size()); }
  const Eigen::Vector3d& vertex(int i) const { return points_[hull_[i]]; }

  // Static stability margin (McGhee and Iswandhi 1979): the smallest horizontal distance from
  // the projected COM to the polygon's edges; positive inside, minus the distance to the
  // polygon outside. A segment (two feet) or a point gives <= 0. NaN without a point.
  double staticMargin(const Eigen::Vector2d& com) const;

  // Force-angle stability margin (Papadopoulos and Rey 1996/2000), the thesis' dynamic
  // stability angle: for every tipping axis a_i (hull edge p_i -> p_i+1) the angle between the
  // net force f acting at the COM (gravity plus inertia, any length) and the axis normal
  // l_i = (I - a_i a_i^T)(p_i+1 - com), both projected normal to the axis,
  //   theta_i = sigma_i * acos(f_i . l_i / (|f_i| |l_i|)),
  // sigma_i = +1 when f tips the robot inwards (stable), -1 outwards; the margin is the minimum
  // over the axes, in radians. A segment gives <= 0. NaN without a point.
  double forceAngleMargin(const Eigen::Vector3d& com, const Eigen::Vector3d& force) const;

 private:
  void buildHull();

  std::vector<Eigen::Vector3d> points_;
  std::vector<int> order_, hull_;
};

}  // namespace ebba::adaptation
