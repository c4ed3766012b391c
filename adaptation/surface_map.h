// SurfaceMap: the multi-level surface map of thesis 3.5 (after Triebel, Pfaff and Burgard 2006)
// that the state context is read from when the robot perceives its terrain itself. Points of the
// range sensors, in the world frame, fall into square cells (8 cm, the robot's foot size); each
// cell keeps several surface patches, one per level, so that a bridge's deck and the ground under
// it are both kept. A patch is the mean height of the points on its surface, their spread, and a
// depth: the vertical extent below the surface that points have covered (a wall, a riser, the
// deck's edge). The traversable-surface filter then keeps, per cell, the patch the robot can
// reach from where it stands, "considering the height of the robot and its maximum step height"
// (3.5), and samples it into the ElevationGrid that estimateContext reads.
//
// The map never sees the simulator's geometry: it is built from points and a pose only, as on
// the real robot (DESIGN: Perception).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "core/elevation_grid.h"

namespace ebba::adaptation {

struct SurfacePatch {
  double height = 0.0;      // m, world z of the surface: the mean of its points (capped weight)
  double depth = 0.0;       // m, vertical extent below `height` that points have covered
  double spread_var = 0.0;  // variance of the surface points about height (weighted like it)
  double weight = 0.0;      // surface points in the mean (at most SurfaceMapOptions::weight_cap)
  double noise_var = 0.0;   // mean measurement variance of those points (m^2)
  // Points just above the surface (within vertical_join): a growing structure. They become the
  // new surface once they outweigh chance (see SurfaceMap::insert).
  double above_height = 0.0, above_weight = 0.0;
  long long points = 0;    // every point this patch took
  double updated_s = 0.0;  // time of its latest point

  double bottom() const { return height - depth; }
  // Spread of the surface points about the mean (m^2): the cell's roughness and the noise.
  double spread() const { return weight > 1.0 ? spread_var : noise_var; }
  // Variance of the height estimate (m^2).
  double variance() const;
};

struct SurfaceMapOptions {
  double cell = 0.08;           // m, edge of a square cell (thesis 3.5: 8 cm x 8 cm)
  double surface_band = 0.04;   // m: a point this close to a patch's height refines it
  double vertical_join = 0.12;  // m: a point this close above or below a patch's extent
                                // extends it; further away it starts another level
  int max_patches = 4;          // per cell; beyond it the least supported patch is dropped
  double weight_cap = 64.0;     // beyond this many points a surface is a moving average
  double max_age_s = 60.0;      // a patch without a point for this long is forgotten (0: never)

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// The traversable-surface filter (3.5): from where the robot stands, a cell's patch is reachable
// from its neighbour's if it lies at most max_step_up above or max_step_down below it and the
// robot fits over it (the next patch above starts at least robot_height higher). Unknown cells
// (not seen) are bridged for at most max_gap_cells in a row, so a sparse far scan still connects.
struct TraversableOptions {
  double max_step_up = 0.2;    // m
  double max_step_down = 0.3;  // m
  double robot_height = 0.3;   // m: clearance the robot needs above a surface
  double seed_radius = 0.3;    // m around the robot whose cells start the fill
  int max_gap_cells = 2;       // unknown cells in a row the fill may cross

  void validate() const;  // std::invalid_argument naming the first bad field
};

struct CellIndex {
  int32_t i = 0, j = 0;  // floor(x / cell), floor(y / cell)
  bool operator==(const CellIndex& o) const { return i == o.i && j == o.j; }
};

class SurfaceMap {
 public:
  explicit SurfaceMap(const SurfaceMapOptions& options = {});

  const SurfaceMapOptions& options() const { return options_; }

  // One point (world frame) measured at time_s with measurement variance (m^2). A non-finite
  // point or variance is refused (counted in rejected()).
  void insert(const Eigen::Vector3d& point, double variance, double time_s);
  void insert(const std::vector<Eigen::Vector3d>& points, double variance, double time_s);
  // Forgets the patches that took no point since time_s - max_age_s; returns how many. Cells
  // whose centre lies within keep_radius of keep_centre stay whatever their age: the robot
  // stands on them or next to them, often where no sensor sees (under its body), and a terrain
  // does not change because nobody looks at it.
  size_t age(double time_s, const Eigen::Vector2d& keep_centre = Eigen::Vector2d::Zero(),
             double keep_radius = 0.0);
  void clear();

  size_t cellCount() const { return cells_.size(); }
  size_t patchCount() const;
  long long inserted() const { return inserted_; }
  long long rejected() const { return rejected_; }

  CellIndex cellOf(double x, double y) const;
  Eigen::Vector2d cellCentre(const CellIndex& c) const;
  // The patches of a cell, lowest first; nullptr for a cell no point fell into.
  const std::vector<SurfacePatch>* patches(const CellIndex& c) const;
  // Every cell with its patches, in no particular order (for drawing and statistics).
  void forEachCell(
      const std::function<void(const CellIndex&, const std::vector<SurfacePatch>&)>& f) const;

  // The traversable surface sampled into an ElevationGrid of the layout of Terrain::sample
  // (heading frame at `centre`, rotated by `yaw`, length x width in patches of `patch`): each
  // patch the height of the reachable surface in the map cell under its centre, NaN where the
  // map has none. `from` is where the robot stands: x, y of its base and z of its feet.
  ElevationGrid sampleTraversable(const Eigen::Vector3d& from, const Eigen::Vector2d& centre,
                                  double yaw, double length, double width, double patch,
                                  const TraversableOptions& t) const;

 private:
  struct KeyHash {
    size_t operator()(int64_t k) const { return std::hash<int64_t>()(k); }
  };
  static int64_t key(const CellIndex& c) {
    // i in the high, j in the low 32 bits; shifted unsigned (a negative int64 shifted left is
    // undefined behaviour before C++20), the same bits as before.
    return static_cast<int64_t>((static_cast<uint64_t>(static_cast<uint32_t>(c.i)) << 32) |
                                static_cast<uint32_t>(c.j));
  }
  void addToSurface(SurfacePatch& s, double z, double variance) const;
  void mergeLevels(std::vector<SurfacePatch>& cell) const;

  SurfaceMapOptions options_;
  std::unordered_map<int64_t, std::vector<SurfacePatch>, KeyHash> cells_;
  long long inserted_ = 0, rejected_ = 0;
};

}  // namespace ebba::adaptation
