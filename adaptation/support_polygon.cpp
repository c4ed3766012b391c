#include "adaptation/support_polygon.h"

#include "core/convex_hull.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace ebba::adaptation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Signed force angle (Papadopoulos and Rey) about the tipping axis from p to q.
double axisAngle(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& com,
                 const Eigen::Vector3d& force) {
  Eigen::Vector3d a = q - p;
  const double len = a.norm();
  if (len <= 0.0) return kNaN;
  a /= len;
  const Eigen::Matrix3d normal = Eigen::Matrix3d::Identity() - a * a.transpose();
  const Eigen::Vector3d l = normal * (q - com);  // from the COM to the axis, normal to it
  const Eigen::Vector3d f = normal * force;      // the part of the force that can tip about a
  const double ln = l.norm(), fn = f.norm();
  if (ln <= 1e-12 || fn <= 1e-12) return 0.0;  // COM on the axis, or force along it
  const double angle = std::acos(std::clamp(f.dot(l) / (fn * ln), -1.0, 1.0));
  // Moment of the force about the axis: for a counter-clockwise hull a negative moment turns
  // the robot inwards (towards the support), which is stable.
  const double moment = ((com - p).cross(force)).dot(a);
  return moment <= 0.0 ? angle : -angle;
}

}  // namespace

void SupportPolygon::build(const std::vector<Eigen::Vector3d>& points) {
  points_.assign(points.begin(), points.end());
  buildHull();
}

void SupportPolygon::buildHull() {
  constexpr double kEps = 1e-12;  // m^2: drop collinear and coincident points
  convexHullXY(points_, kEps, order_, hull_);
}

double SupportPolygon::staticMargin(const Eigen::Vector2d& com) const {
  const int m = size();
  if (m == 0) return kNaN;
  if (m == 1) return -(vertex(0).head<2>() - com).norm();
  // Signed distances to the edge lines (left of a counter-clockwise edge is inside). A segment
  // is a two-edge polygon p0 -> p1 -> p0, whose signed distances are +-d.
  double inside = std::numeric_limits<double>::infinity();
  bool outside = false;
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector2d a = vertex(i).head<2>(), b = vertex((i + 1) % m).head<2>();
    const Eigen::Vector2d e = b - a;
    const double d = (e.x() * (com.y() - a.y()) - e.y() * (com.x() - a.x())) / e.norm();
    if (d < 0.0) outside = true;
    inside = std::min(inside, d);
  }
  if (!outside) return inside;
  double dist = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    dist = std::min(dist, segmentDistance(com, vertex(i).head<2>(), vertex((i + 1) % m).head<2>()));
  }
  return -dist;
}

double SupportPolygon::forceAngleMargin(const Eigen::Vector3d& com,
                                        const Eigen::Vector3d& force) const {
  const int m = size();
  if (m == 0) return kNaN;
  if (m == 1) {  // balancing on one point: the angle between the force and the point
    const Eigen::Vector3d l = vertex(0) - com;
    const double ln = l.norm(), fn = force.norm();
    if (ln <= 1e-12 || fn <= 1e-12) return 0.0;
    return -std::acos(std::clamp(force.dot(l) / (ln * fn), -1.0, 1.0));
  }
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    const double t = axisAngle(vertex(i), vertex((i + 1) % m), com, force);
    if (std::isfinite(t)) margin = std::min(margin, t);
  }
  return std::isfinite(margin) ? margin : kNaN;
}

}  // namespace ebba::adaptation
