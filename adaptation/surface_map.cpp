#include "adaptation/surface_map.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>

namespace ebba::adaptation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Points just above a surface become its new height once there are this many and they weigh a
// quarter of the surface; each surface point decays them, so stray noise never promotes.
constexpr double kPromoteMin = 3.0;
constexpr double kPromoteShare = 0.25;
constexpr double kAboveDecay = 0.98;
// The largest region sampleTraversable fills (cells), against a runaway ROI.
constexpr long long kMaxFillCells = 4'000'000;

void requirePositive(double v, const char* field) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(field) + " must be a positive number, not " +
                                std::to_string(v));
  }
}

void requireNonNegative(double v, const char* field) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(field) + " must be a number >= 0, not " +
                                std::to_string(v));
  }
}

}  // namespace

double SurfacePatch::variance() const {
  return std::max(spread(), noise_var) / std::max(weight, 1.0);
}

void SurfaceMapOptions::validate() const {
  requirePositive(cell, "cell");
  requirePositive(surface_band, "surface_band");
  requirePositive(vertical_join, "vertical_join");
  if (vertical_join < surface_band) {
    throw std::invalid_argument("vertical_join must be at least surface_band");
  }
  if (max_patches < 1) throw std::invalid_argument("max_patches must be at least 1");
  if (!(weight_cap >= 1.0) || !std::isfinite(weight_cap)) {
    throw std::invalid_argument("weight_cap must be a number >= 1");
  }
  requireNonNegative(max_age_s, "max_age_s");
}

void TraversableOptions::validate() const {
  requireNonNegative(max_step_up, "max_step_up");
  requireNonNegative(max_step_down, "max_step_down");
  requireNonNegative(robot_height, "robot_height");
  requireNonNegative(seed_radius, "seed_radius");
  if (max_gap_cells < 0) throw std::invalid_argument("max_gap_cells must be >= 0");
}

SurfaceMap::SurfaceMap(const SurfaceMapOptions& options) : options_(options) {
  options_.validate();
}

CellIndex SurfaceMap::cellOf(double x, double y) const {
  return {static_cast<int32_t>(std::floor(x / options_.cell)),
          static_cast<int32_t>(std::floor(y / options_.cell))};
}

Eigen::Vector2d SurfaceMap::cellCentre(const CellIndex& c) const {
  return {(c.i + 0.5) * options_.cell, (c.j + 0.5) * options_.cell};
}

const std::vector<SurfacePatch>* SurfaceMap::patches(const CellIndex& c) const {
  const auto it = cells_.find(key(c));
  return it == cells_.end() ? nullptr : &it->second;
}

void SurfaceMap::forEachCell(
    const std::function<void(const CellIndex&, const std::vector<SurfacePatch>&)>& f) const {
  for (const auto& [k, patches] : cells_) {
    const CellIndex c{static_cast<int32_t>(k >> 32), static_cast<int32_t>(k & 0xffffffff)};
    f(c, patches);
  }
}

size_t SurfaceMap::patchCount() const {
  size_t n = 0;
  for (const auto& kv : cells_) n += kv.second.size();
  return n;
}

void SurfaceMap::clear() {
  cells_.clear();
  inserted_ = rejected_ = 0;
}

// The surface's mean and spread as an exponentially weighted Welford recursion: the exact mean
// and population variance of its points until weight_cap, then a moving average, so a surface
// that changes (or a pose that drifts) is followed (the map's ageing, with age()).
void SurfaceMap::addToSurface(SurfacePatch& s, double z, double variance) const {
  const double w = std::min(s.weight + 1.0, options_.weight_cap);
  const double delta = z - s.height;
  s.height += delta / w;
  s.spread_var = (1.0 - 1.0 / w) * (s.spread_var + delta * delta / w);
  s.noise_var += (variance - s.noise_var) / w;
  s.weight = w;
  s.above_weight *= kAboveDecay;
}

// Levels whose vertical extents come within vertical_join are one structure (Triebel's merge of
// patches): the upper one's surface stands, its depth reaches down to the lower one's bottom.
void SurfaceMap::mergeLevels(std::vector<SurfacePatch>& cell) const {
  std::sort(cell.begin(), cell.end(),
            [](const SurfacePatch& a, const SurfacePatch& b) { return a.height < b.height; });
  for (size_t k = 1; k < cell.size();) {
    SurfacePatch& lower = cell[k - 1];
    SurfacePatch& upper = cell[k];
    if (upper.bottom() - options_.vertical_join <= lower.height) {
      upper.depth = upper.height - std::min(upper.bottom(), lower.bottom());
      upper.points += lower.points;
      upper.updated_s = std::max(upper.updated_s, lower.updated_s);
      cell.erase(cell.begin() + static_cast<std::ptrdiff_t>(k - 1));
      k = std::max<size_t>(k - 1, 1);
    } else {
      ++k;
    }
  }
}

void SurfaceMap::insert(const Eigen::Vector3d& point, double variance, double time_s) {
  if (!point.allFinite() || !std::isfinite(variance) || variance < 0.0 || !std::isfinite(time_s)) {
    ++rejected_;
    return;
  }
  ++inserted_;
  std::vector<SurfacePatch>& cell = cells_[key(cellOf(point.x(), point.y()))];
  const double z = point.z();
  const double band = options_.surface_band, join = options_.vertical_join;
  auto touched = [&](SurfacePatch& s) {
    ++s.points;
    s.updated_s = time_s;
    mergeLevels(cell);
  };
  // On a surface: the nearest within the band refines its height.
  SurfacePatch* nearest = nullptr;
  for (SurfacePatch& s : cell) {
    if (std::abs(z - s.height) <= band &&
        (!nearest || std::abs(z - s.height) < std::abs(z - nearest->height))) {
      nearest = &s;
    }
  }
  if (nearest) {
    addToSurface(*nearest, z, variance);
    touched(*nearest);
    return;
  }
  for (SurfacePatch& s : cell) {
    if (z > s.height && z <= s.height + join) {
      // Just above a surface: a structure growing up (a riser, a wall) or noise. Enough such
      // points, against the surface's own weight, make their mean the surface.
      s.above_height = (s.above_height * s.above_weight + z) / (s.above_weight + 1.0);
      s.above_weight += 1.0;
      if (s.above_weight >= std::max(kPromoteMin, kPromoteShare * s.weight)) {
        s.depth += s.above_height - s.height;
        s.height = s.above_height;
        s.weight = s.above_weight;
        s.spread_var = variance;
        s.noise_var = variance;
        s.above_weight = 0.0;
      }
      touched(s);
      return;
    }
    if (z < s.height && z >= s.bottom() - join) {
      // Below the surface, within its vertical extent or just below it: the extent grows.
      s.depth = std::max(s.depth, s.height - z);
      touched(s);
      return;
    }
  }
  // Another level of this cell.
  SurfacePatch n;
  n.height = z;
  n.weight = 1.0;
  n.noise_var = variance;
  n.spread_var = variance;
  n.points = 1;
  n.updated_s = time_s;
  cell.push_back(n);
  mergeLevels(cell);
  if (static_cast<int>(cell.size()) > options_.max_patches) {
    // The least supported level goes (the oldest of equals): a stray return, not a surface.
    auto weakest = std::min_element(
        cell.begin(), cell.end(), [](const SurfacePatch& a, const SurfacePatch& b) {
          return a.points != b.points ? a.points < b.points : a.updated_s < b.updated_s;
        });
    cell.erase(weakest);
  }
}

void SurfaceMap::insert(const std::vector<Eigen::Vector3d>& points, double variance,
                        double time_s) {
  for (const Eigen::Vector3d& p : points) insert(p, variance, time_s);
}

size_t SurfaceMap::age(double time_s, const Eigen::Vector2d& keep_centre, double keep_radius) {
  if (options_.max_age_s <= 0.0) return 0;
  const double oldest = time_s - options_.max_age_s;
  const double keep2 = keep_radius > 0.0 ? keep_radius * keep_radius : -1.0;
  size_t forgotten = 0;
  for (auto it = cells_.begin(); it != cells_.end();) {
    auto& cell = it->second;
    const CellIndex c{static_cast<int32_t>(it->first >> 32),
                      static_cast<int32_t>(it->first & 0xffffffff)};
    if ((cellCentre(c) - keep_centre).squaredNorm() <= keep2) {
      ++it;
      continue;
    }
    const size_t before = cell.size();
    cell.erase(std::remove_if(cell.begin(), cell.end(),
                              [&](const SurfacePatch& s) { return s.updated_s < oldest; }),
               cell.end());
    forgotten += before - cell.size();
    it = cell.empty() ? cells_.erase(it) : std::next(it);
  }
  return forgotten;
}

ElevationGrid SurfaceMap::sampleTraversable(const Eigen::Vector3d& from,
                                            const Eigen::Vector2d& centre, double yaw,
                                            double length, double width, double patch,
                                            const TraversableOptions& t) const {
  t.validate();
  requirePositive(patch, "patch");
  requireNonNegative(length, "length");
  requireNonNegative(width, "width");
  if (!from.allFinite() || !centre.allFinite() || !std::isfinite(yaw)) {
    throw std::invalid_argument(
        "sampleTraversable: the robot's position and the ROI must be finite");
  }
  const double rows = std::max(1.0, std::round(length / patch));
  const double cols = std::max(1.0, std::round(width / patch));
  if (rows * cols > static_cast<double>(kMaxFillCells)) {
    throw std::invalid_argument("sampleTraversable: the region of interest (" +
                                std::to_string(rows) + " x " + std::to_string(cols) +
                                " patches) is too large");
  }
  ElevationGrid g;
  g.rows = static_cast<int>(rows);
  g.cols = static_cast<int>(cols);
  g.patch = patch;
  g.origin = centre;
  g.yaw = yaw;
  g.heights.assign(static_cast<size_t>(g.rows) * g.cols, kNaN);

  // The region filled: the ROI's corners and the robot's seed disk, plus the gap the fill may
  // cross, in cells.
  double x0 = from.x() - t.seed_radius, x1 = from.x() + t.seed_radius;
  double y0 = from.y() - t.seed_radius, y1 = from.y() + t.seed_radius;
  for (int r : {0, g.rows - 1}) {
    for (int c : {0, g.cols - 1}) {
      const Eigen::Vector2d w = g.worldCentre(r, c);
      x0 = std::min(x0, w.x() - patch);
      x1 = std::max(x1, w.x() + patch);
      y0 = std::min(y0, w.y() - patch);
      y1 = std::max(y1, w.y() + patch);
    }
  }
  const int margin = t.max_gap_cells + 1;
  const CellIndex lo = cellOf(x0, y0), hi = cellOf(x1, y1);
  const long long i0 = static_cast<long long>(lo.i) - margin,
                  j0 = static_cast<long long>(lo.j) - margin;
  const long long ni = static_cast<long long>(hi.i) + margin - i0 + 1;
  const long long nj = static_cast<long long>(hi.j) + margin - j0 + 1;
  if (ni * nj > kMaxFillCells) {
    throw std::invalid_argument("sampleTraversable: the region (" + std::to_string(ni) + " x " +
                                std::to_string(nj) + " cells) is too large");
  }
  struct Node {
    double h = kNaN;    // the reachable surface's height (NaN: not reached, or a gap)
    double ref = kNaN;  // the height the fill continues from (a gap's: its parent's)
    int gap = -1;       // unknown cells crossed to get here; -1: not visited
  };
  std::vector<Node> nodes(static_cast<size_t>(ni * nj));
  auto at = [&](long long i, long long j) -> Node& {
    return nodes[static_cast<size_t>((i - i0) * nj + (j - j0))];
  };
  // The patch of cell c reachable from a surface at height ref, the nearest in height.
  auto reachable = [&](const std::vector<SurfacePatch>& cell, double ref) {
    double best = kNaN;
    for (size_t k = 0; k < cell.size(); ++k) {
      const double dh = cell[k].height - ref;
      if (dh > t.max_step_up || dh < -t.max_step_down) continue;
      const double clearance = k + 1 < cell.size() ? cell[k + 1].bottom() - cell[k].height : 1e300;
      if (clearance < t.robot_height) continue;
      if (std::isnan(best) || std::abs(dh) < std::abs(best - ref)) best = cell[k].height;
    }
    return best;
  };
  std::deque<std::pair<long long, long long>> queue;
  auto visit = [&](long long i, long long j, double ref, int gap) {
    Node& n = at(i, j);
    const auto* cell = patches({static_cast<int32_t>(i), static_cast<int32_t>(j)});
    const double h = cell ? reachable(*cell, ref) : kNaN;
    if (!std::isnan(h)) {
      n = {h, h, 0};
    } else if (!cell && gap + 1 <= t.max_gap_cells) {
      n = {kNaN, ref, gap + 1};
    } else {
      return;  // known but out of reach from here: another neighbour may reach it
    }
    queue.emplace_back(i, j);
  };
  // Seeds: the cells within seed_radius of the robot, from the height of its feet. Cells not
  // seen there (the blind spot under a forward-looking sensor) are where the robot stands.
  const CellIndex home = cellOf(from.x(), from.y());
  const int seed_cells = static_cast<int>(std::ceil(t.seed_radius / options_.cell));
  for (int di = -seed_cells; di <= seed_cells; ++di) {
    for (int dj = -seed_cells; dj <= seed_cells; ++dj) {
      const CellIndex c{home.i + di, home.j + dj};
      if ((cellCentre(c) - from.head<2>()).norm() > t.seed_radius + 0.5 * options_.cell &&
          !(di == 0 && dj == 0)) {
        continue;
      }
      Node& n = at(c.i, c.j);
      if (n.gap >= 0) continue;
      const auto* cell = patches(c);
      const double h = cell ? reachable(*cell, from.z()) : kNaN;
      if (!std::isnan(h)) {
        n = {h, h, 0};
      } else if (!cell) {
        n = {kNaN, from.z(), 0};
      } else {
        continue;
      }
      queue.emplace_back(c.i, c.j);
    }
  }
  // Breadth first over the 8 neighbours, inside the region.
  while (!queue.empty()) {
    const auto [i, j] = queue.front();
    queue.pop_front();
    const Node n = at(i, j);
    for (int di = -1; di <= 1; ++di) {
      for (int dj = -1; dj <= 1; ++dj) {
        const long long a = i + di, b = j + dj;
        if ((di == 0 && dj == 0) || a < i0 || b < j0 || a >= i0 + ni || b >= j0 + nj) continue;
        if (at(a, b).gap >= 0) continue;
        visit(a, b, n.ref, std::isnan(n.h) ? n.gap : 0);
      }
    }
  }
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const Eigen::Vector2d w = g.worldCentre(r, c);
      const CellIndex k = cellOf(w.x(), w.y());
      g.at(r, c) = at(k.i, k.j).h;
    }
  }
  return g;
}

}  // namespace ebba::adaptation
