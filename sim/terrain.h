// Terrain: the static geometry of a track (thesis 4.4.1) built into a World, with height queries
// against exactly what the robots collide with, elevation grids for the state context (3.5) and
// render-neutral shapes for the 3D view.
#pragma once

#include <ode/ode.h>

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <vector>

#include "core/elevation_grid.h"
#include "sim/snapshot.h"
#include "sim/track.h"
#include "sim/world.h"

namespace ebba::sim {

// Lifetime: a Terrain must be destroyed before its World. The World's terrain space owns (and
// on destruction frees) the box and plane geometries; the Terrain owns the ODE heightfield data,
// so its destructor first destroys the heightfield geometries that use the data, then the data.
class Terrain {
 public:
  Terrain(World& world, const TrackSpec& track);
  ~Terrain();
  Terrain(const Terrain&) = delete;
  Terrain& operator=(const Terrain&) = delete;

  const TrackSpec& track() const { return track_; }

  // Height (world z) of the top-most terrain surface at (x, y): a vertical ODE ray from above
  // the highest element, collided against the World's terrain space (ground plane included),
  // so it is what a foot standing there touches. Thread-safe among queries (a mutex guards the
  // ray), but not concurrent with World::step().
  double heightAt(double x, double y) const;

  // An elevation grid over a `length` (along yaw) x `width` rectangle centred at `center` in the
  // frame rotated by `yaw` (rad): round(length / patch) x round(width / patch) patches (at least
  // 1 x 1), each the height at the patch centre (subsamples = 1) or the maximum over a
  // subsamples x subsamples grid of points inside the patch (conservative for obstacles).
  ElevationGrid sample(const Eigen::Vector2d& center, double yaw, double length, double width,
                       double patch = 0.08, int subsamples = 1) const;

  // Static shapes for the 3D view: the ground plane (a Plane covering the bounds plus a 2 m
  // margin) first, then every element's boxes and heightfields. Built once, shared.
  std::shared_ptr<const std::vector<Shape>> staticShapes() const { return shapes_; }

  // The track path draped over the terrain for the 3D view (Snapshot::path): points every
  // `spacing` m along the polyline (and at its corners), `lift` m above heightAt.
  std::shared_ptr<const std::vector<Eigen::Vector3d>> pathOnTerrain(double spacing = 0.1,
                                                                    double lift = 0.01) const;

  // Number of ODE geometries the terrain added to the World (plane included).
  size_t geomCount() const { return geom_count_; }
  // Highest point of the terrain's geometry (m), from the axis-aligned bounding boxes.
  double topZ() const { return top_z_; }

 private:
  void addBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size,
              const Eigen::Matrix3d& rotation, const SurfaceParams& surface, const Color& color,
              std::vector<Shape>& shapes);
  void addHeightfield(const HeightfieldElement& hf, const SurfaceParams& surface,
                      const Color& color, std::vector<Shape>& shapes);

  World& world_;
  TrackSpec track_;
  std::shared_ptr<const std::vector<Shape>> shapes_;
  std::vector<dGeomID> heightfield_geoms_;
  std::vector<dHeightfieldDataID> heightfield_data_;
  dGeomID ray_ = nullptr;  // in no space; owned here
  mutable std::mutex ray_mutex_;
  size_t geom_count_ = 0;
  double top_z_ = 0.0;
};

}  // namespace ebba::sim
