// Render-neutral snapshot of everything visible in the simulation: shapes with size, pose and
// colour. The 3D view draws only this; it never touches ODE.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace ebba::sim {

struct Color {
  float r = 0.7f, g = 0.7f, b = 0.7f, a = 1.0f;
};

// A regular grid of heights, centred on the owning shape's pose (x along columns).
struct HeightFieldData {
  int nx = 0, ny = 0;         // samples along x and y
  double dx = 0.0, dy = 0.0;  // spacing (m)
  std::vector<float> z;       // ny rows of nx heights, row-major, relative to the shape pose
  double height(int ix, int iy) const { return z[static_cast<size_t>(iy) * nx + ix]; }
};

enum class ShapeKind { Box, Sphere, Cylinder, Capsule, Plane, HeightField, Mesh };

struct Shape {
  ShapeKind kind = ShapeKind::Box;
  // Box: full extents x, y, z. Sphere: radius in x. Cylinder/Capsule: radius in x, length (of the
  // cylindrical part) in y, axis along local z. Plane: visual extents x, y. HeightField: unused.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Color color;
  std::shared_ptr<const HeightFieldData> heightfield;  // HeightField only
  // Mesh only: the mesh file (absolute path; any format the viewer reads, e.g. dae, stl, obj,
  // ply), its scale per axis, and whether `color` applies (false: the file's own materials).
  std::shared_ptr<const std::string> mesh_file;
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  bool mesh_colored = true;
  int body = -1;  // robot body index for dynamic shapes, -1 for static terrain
};

// What the station adds to the view of the robot's perception (render-neutral; shared between
// snapshots until it changes, so the view rebuilds its drawing only then).
// The sensed surface map: one square per surface patch, at the patch's height.
struct MapOverlay {
  double cell = 0.08;                    // m, edge of a map cell
  std::vector<Eigen::Vector3f> patches;  // x, y of the cell's centre and the patch's height
  float z_min = 0.0f, z_max = 0.0f;      // range of the heights (the colour scale)
  size_t cells = 0;                      // map cells (a cell may hold several patches)
};

// The latest scan of each range sensor: a ray from the sensor to each measured point.
struct RayOverlay {
  struct Scan {
    std::string sensor;
    Eigen::Vector3f origin = Eigen::Vector3f::Zero();
    std::vector<Eigen::Vector3f> ends;  // a return, or the ray's end at max range
    std::vector<uint8_t> hit;           // per ray: 1 for a return
  };
  std::vector<Scan> scans;
};

struct Snapshot {
  double time_s = 0.0;
  std::shared_ptr<const std::vector<Shape>> terrain;         // static; shared between snapshots
  std::vector<Shape> robot;                                  // dynamic, in world coordinates
  std::shared_ptr<const std::vector<Eigen::Vector3d>> path;  // track path on the terrain
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();   // robot base (camera focus)
  double base_yaw = 0.0;                                     // rad
  std::vector<Eigen::Vector3d> contact_points;               // foot contact points this step
  // The support polygon (convex hull of the feet in contact, counter-clockwise, on the ground)
  // and the centre of mass projected along gravity onto the terrain.
  std::vector<Eigen::Vector3d> support_polygon;
  Eigen::Vector3d com_ground = Eigen::Vector3d::Zero();
  // Sensed perception only (null otherwise): the surface map and the sensors' latest rays.
  std::shared_ptr<const MapOverlay> map;
  std::shared_ptr<const RayOverlay> rays;
};

}  // namespace ebba::sim
