// Track elements as ODE-ready primitives: every element except a heightfield becomes a list of
// oriented boxes (a ramp is a rotated box sunk under the ground plus plateau boxes, a stepping
// field one box per cell...). Pure geometry, so the shapes can be checked without a World.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "sim/snapshot.h"
#include "sim/track.h"

namespace ebba::sim {

struct TerrainBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  // full extents in the box frame
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Color color;
};

// The boxes of one element (empty for a heightfield), coloured with the element's colour.
std::vector<TerrainBox> elementBoxes(const TrackElement& element);

// The element's colour: its own `color`, else a default per element type.
Color elementColor(const TrackElement& element);

// R = Rz(yaw) Ry(pitch) Rx(roll), angles in degrees.
Eigen::Matrix3d rotationZYX(double yaw_deg, double pitch_deg, double roll_deg);

}  // namespace ebba::sim
