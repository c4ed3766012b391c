#include "sim/terrain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/units.h"
#include "sim/track_elements.h"

namespace ebba::sim {

namespace {

const double kDeg = deg2rad(1.0);

void toOde(const Eigen::Matrix3d& m, dMatrix3 r) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[4 * i + j] = m(i, j);
    r[4 * i + 3] = 0.0;
  }
}

struct RayQuery {
  dGeomID ray;
  double top = -1e300;
  bool hit = false;
};

void rayCallback(void* data, dGeomID a, dGeomID b) {
  auto* q = static_cast<RayQuery*>(data);
  dGeomID other = a == q->ray ? b : a;
  if (dGeomIsSpace(other)) {
    dSpaceCollide2(q->ray, other, data, &rayCallback);
    return;
  }
  dContactGeom contacts[8];
  const int n = dCollide(q->ray, other, 8, contacts, sizeof(dContactGeom));
  for (int i = 0; i < n; ++i) {
    q->top = std::max(q->top, static_cast<double>(contacts[i].pos[2]));
    q->hit = true;
  }
}

SurfaceParams surfaceOf(const GroundSpec& g, const std::optional<double>& mu) {
  SurfaceParams s;
  s.mu = mu ? *mu : g.mu;
  s.softness = {g.stiffness, g.damping};
  return s;
}

}  // namespace

Terrain::Terrain(World& world, const TrackSpec& track) : world_(world), track_(track) {
  ensureOdeInitialized();
  auto shapes = std::make_shared<std::vector<Shape>>();

  // Ground plane at z = 0 (infinite for ODE; drawn over the bounds plus a margin).
  dGeomID plane = dCreatePlane(world_.terrainSpace(), 0, 0, 1, 0);
  world_.registerGeom(plane, GeomInfo{GeomOwner::Terrain, surfaceOf(track_.ground, {})});
  ++geom_count_;
  Shape ground;
  ground.kind = ShapeKind::Plane;
  const double margin = 2.0;
  const TrackBounds& b = track_.bounds;
  ground.size = {b.x_max - b.x_min + 2 * margin, b.y_max - b.y_min + 2 * margin, 0.0};
  ground.position = {0.5 * (b.x_min + b.x_max), 0.5 * (b.y_min + b.y_max), 0.0};
  ground.color = {0.80f, 0.83f, 0.78f, 1.0f};
  shapes->push_back(ground);

  for (const TrackElement& e : track_.elements) {
    const SurfaceParams surface = surfaceOf(track_.ground, e.mu);
    if (const auto* hf = std::get_if<HeightfieldElement>(&e.shape)) {
      addHeightfield(*hf, surface, elementColor(e), *shapes);
      continue;
    }
    for (const TerrainBox& box : elementBoxes(e)) {
      addBox(box.center, box.size, box.rotation, surface, box.color, *shapes);
    }
  }
  shapes_ = shapes;
  ray_ = dCreateRay(nullptr, 1.0);
  dGeomRaySetClosestHit(ray_, 1);
}

Terrain::~Terrain() {
  dGeomDestroy(ray_);
  // The heightfield geometries reference the data: remove them from the World's space and
  // destroy them before the data (box and plane geometries are left to the space cleanup).
  for (dGeomID g : heightfield_geoms_) dGeomDestroy(g);
  for (dHeightfieldDataID d : heightfield_data_) dGeomHeightfieldDataDestroy(d);
}

void Terrain::addBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size,
                     const Eigen::Matrix3d& rotation, const SurfaceParams& surface,
                     const Color& color, std::vector<Shape>& shapes) {
  dGeomID g = dCreateBox(world_.terrainSpace(), size.x(), size.y(), size.z());
  dGeomSetPosition(g, center.x(), center.y(), center.z());
  dMatrix3 r;
  toOde(rotation, r);
  dGeomSetRotation(g, r);
  world_.registerGeom(g, GeomInfo{GeomOwner::Terrain, surface});
  ++geom_count_;
  dReal aabb[6];
  dGeomGetAABB(g, aabb);
  top_z_ = std::max(top_z_, static_cast<double>(aabb[5]));

  Shape s;
  s.kind = ShapeKind::Box;
  s.size = size;
  s.position = center;
  s.orientation = Eigen::Quaterniond(rotation);
  s.color = color;
  shapes.push_back(s);
}

namespace {

// A heightfield's grid as it goes into ODE: axis-aligned in the world. ODE 0.16 computes the
// bounding box of a placeable heightfield that is rotated about the vertical axis too small
// (collisions near its corners are missed by the broad phase), so a yawed heightfield is
// resampled (bilinear, at <= 2.5 cm) onto an axis-aligned grid over its bounding box. Samples
// within one spacing outside the yawed rectangle take the height of its nearest edge (so that
// the surface inside is exact up to its border); samples farther out lie 0.1 m below the ground
// plane, hidden and never touched.
struct AlignedGrid {
  int nx = 0, ny = 0;
  double sx = 0.0, sy = 0.0;
  std::vector<double> z;  // ny rows of nx, row 0 at -y, relative to the element's base
};

AlignedGrid alignedGrid(const HeightfieldElement& hf) {
  AlignedGrid g;
  const double yaw = std::remainder(hf.yaw_deg, 360.0);
  if (std::fabs(yaw) < 1e-9) {
    g.nx = hf.nx;
    g.ny = hf.ny;
    g.sx = hf.size.x();
    g.sy = hf.size.y();
    g.z = hf.heights;
    return g;
  }
  const double c = std::cos(yaw * kDeg), s = std::sin(yaw * kDeg);
  const double hx = 0.5 * hf.size.x(), hy = 0.5 * hf.size.y();
  const double ex = std::fabs(c) * hx + std::fabs(s) * hy;
  const double ey = std::fabs(s) * hx + std::fabs(c) * hy;
  double h = std::min(hf.dx(), hf.dy());
  if (h > 0.025) h /= std::ceil(h / 0.025);
  h = std::max(h, std::sqrt(4.0 * ex * ey / 4e6));  // at most ~4 million samples
  g.nx = static_cast<int>(std::ceil(2.0 * ex / h)) + 1;
  g.ny = static_cast<int>(std::ceil(2.0 * ey / h)) + 1;
  g.sx = (g.nx - 1) * h;
  g.sy = (g.ny - 1) * h;
  g.z.resize(static_cast<size_t>(g.nx) * g.ny);
  const double hidden = -hf.base - 0.1;
  for (int iy = 0; iy < g.ny; ++iy) {
    for (int ix = 0; ix < g.nx; ++ix) {
      const double x = -0.5 * g.sx + ix * h, y = -0.5 * g.sy + iy * h;
      const double fx = (c * x + s * y + hx) / hf.dx();  // into the element frame, in samples
      const double fy = (-s * x + c * y + hy) / hf.dy();
      double z = hidden;
      const double mx = 1.5 * h / hf.dx(), my = 1.5 * h / hf.dy();  // margin, in samples
      if (fx >= -mx && fy >= -my && fx <= hf.nx - 1 + mx && fy <= hf.ny - 1 + my) {
        const int i = std::clamp(static_cast<int>(fx), 0, hf.nx - 2);
        const int j = std::clamp(static_cast<int>(fy), 0, hf.ny - 2);
        const double tx = std::clamp(fx - i, 0.0, 1.0), ty = std::clamp(fy - j, 0.0, 1.0);
        const double a = hf.height(i, j) + (hf.height(i + 1, j) - hf.height(i, j)) * tx;
        const double b = hf.height(i, j + 1) + (hf.height(i + 1, j + 1) - hf.height(i, j + 1)) * tx;
        z = a + (b - a) * ty;
      }
      g.z[static_cast<size_t>(iy) * g.nx + ix] = z;
    }
  }
  return g;
}

}  // namespace

void Terrain::addHeightfield(const HeightfieldElement& hf, const SurfaceParams& surface,
                             const Color& color, std::vector<Shape>& shapes) {
  const AlignedGrid grid = alignedGrid(hf);
  // ODE heightfields are y-up with samples along local x (width) and local z (depth). Rotating
  // by +90 deg about x makes local y world z and local z world -y, so ODE's depth row iz is our
  // row ny - 1 - iz.
  std::vector<double> ode(grid.z.size());
  double lo = 1e300, hi = -1e300;
  for (int iz = 0; iz < grid.ny; ++iz) {
    for (int ix = 0; ix < grid.nx; ++ix) {
      const double h = grid.z[static_cast<size_t>(grid.ny - 1 - iz) * grid.nx + ix];
      ode[static_cast<size_t>(iz) * grid.nx + ix] = h;
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
  }
  const double thickness = 0.2;  // solid below the lowest sample
  dHeightfieldDataID data = dGeomHeightfieldDataCreate();
  dGeomHeightfieldDataBuildDouble(data, ode.data(), 1, grid.sx, grid.sy, grid.nx, grid.ny, 1.0, 0.0,
                                  thickness, 0);
  dGeomHeightfieldDataSetBounds(data, lo, std::max(hi, lo + 1e-6));
  heightfield_data_.push_back(data);
  dGeomID g = dCreateHeightfield(world_.terrainSpace(), data, 1);
  heightfield_geoms_.push_back(g);
  dMatrix3 rm;
  toOde(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix(), rm);
  dGeomSetPosition(g, hf.center.x(), hf.center.y(), hf.base);
  dGeomSetRotation(g, rm);
  world_.registerGeom(g, GeomInfo{GeomOwner::Terrain, surface});
  ++geom_count_;
  top_z_ = std::max(top_z_, hf.base + hi);

  // The view gets the element's own grid and yaw (identical inside the rectangle).
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(hf.yaw_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto data_view = std::make_shared<HeightFieldData>();
  data_view->nx = hf.nx;
  data_view->ny = hf.ny;
  data_view->dx = hf.dx();
  data_view->dy = hf.dy();
  data_view->z.assign(hf.heights.begin(), hf.heights.end());
  Shape s;
  s.kind = ShapeKind::HeightField;
  s.position = {hf.center.x(), hf.center.y(), hf.base};
  s.orientation = Eigen::Quaterniond(yaw);
  s.color = color;
  s.heightfield = data_view;
  shapes.push_back(s);
}

double Terrain::heightAt(double x, double y) const {
  std::lock_guard<std::mutex> lock(ray_mutex_);
  const double z0 = top_z_ + 1.0;
  dGeomRaySetLength(ray_, z0 + 1.0);
  dGeomRaySet(ray_, x, y, z0, 0.0, 0.0, -1.0);
  RayQuery q{ray_};
  dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(world_.terrainSpace()), &q, &rayCallback);
  return q.hit ? q.top : 0.0;  // no hit can only happen without a ground plane
}

std::shared_ptr<const std::vector<Eigen::Vector3d>> Terrain::pathOnTerrain(double spacing,
                                                                           double lift) const {
  if (!(spacing > 0.0)) throw std::invalid_argument("Terrain::pathOnTerrain: spacing must be > 0");
  auto out = std::make_shared<std::vector<Eigen::Vector3d>>();
  const auto& path = track_.path;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i], b = path[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      out->emplace_back(p.x(), p.y(), heightAt(p.x(), p.y()) + lift);
    }
  }
  if (!path.empty()) {
    out->emplace_back(path.back().x(), path.back().y(),
                      heightAt(path.back().x(), path.back().y()) + lift);
  }
  return out;
}

ElevationGrid Terrain::sample(const Eigen::Vector2d& center, double yaw, double length,
                              double width, double patch, int subsamples) const {
  if (!(patch > 0.0) || !(length >= 0.0) || !(width >= 0.0) || subsamples < 1) {
    throw std::invalid_argument("Terrain::sample: patch must be > 0, sizes >= 0, subsamples >= 1");
  }
  ElevationGrid g;
  g.rows = std::max(1, static_cast<int>(std::lround(length / patch)));
  g.cols = std::max(1, static_cast<int>(std::lround(width / patch)));
  g.patch = patch;
  g.origin = center;
  g.yaw = yaw;
  g.heights.assign(static_cast<size_t>(g.rows) * g.cols, 0.0);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const Eigen::Vector2d l = g.localCentre(r, c);
      double h = -1e300;
      for (int a = 0; a < subsamples; ++a) {
        for (int b = 0; b < subsamples; ++b) {
          const double du = ((a + 0.5) / subsamples - 0.5) * patch;
          const double dv = ((b + 0.5) / subsamples - 0.5) * patch;
          const double lx = l.x() + du, ly = l.y() + dv;
          h = std::max(h, heightAt(center.x() + cy * lx - sy * ly, center.y() + sy * lx + cy * ly));
        }
      }
      g.at(r, c) = h;
    }
  }
  return g;
}

}  // namespace ebba::sim
