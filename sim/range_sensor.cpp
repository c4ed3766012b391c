#include "sim/range_sensor.h"

#include <algorithm>
#include <cmath>

#include "sim/simulation.h"

namespace ebba::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;

struct CastQuery {
  dGeomID ray;      // the whole ray
  dGeomID segment;  // a piece of it, for heightfields
  Eigen::Vector3d origin, dir;
  double best;
  bool hit = false;
};

// Nearest contact of a ray geometry with a geometry, as a distance from the ray's origin.
bool nearestHit(dGeomID ray, dGeomID other, double& depth) {
  // A heightfield may report several triangles along the ray: the nearest is the surface seen.
  dContactGeom contacts[16];
  const int n = dCollide(ray, other, 16, contacts, sizeof(dContactGeom));
  bool found = false;
  for (int i = 0; i < n; ++i) {
    const double d = contacts[i].depth;  // for a ray: distance from its origin
    if (d >= 0.0 && (!found || d < depth)) {
      depth = d;
      found = true;
    }
  }
  return found;
}

// The part [t0, t1] of the ray inside an axis-aligned box (slab method); false if none.
bool clipToBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const dReal* aabb, double& t0,
               double& t1) {
  for (int k = 0; k < 3; ++k) {
    const double lo = aabb[2 * k], hi = aabb[2 * k + 1];
    if (std::fabs(d[k]) < 1e-12) {
      if (o[k] < lo || o[k] > hi) return false;
      continue;
    }
    double a = (lo - o[k]) / d[k], b = (hi - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

// ODE collides a ray with a heightfield by testing every cell under the ray's bounding box, so
// a long slanted ray costs the square of its length. The ray is clipped to the heightfield's
// bounding box and cast in pieces of kSegment m from the near end: the first piece that hits
// holds the nearest hit of the whole ray, so the result is the same intersection.
constexpr double kSegment = 0.1;

void castHeightfield(CastQuery& q, dGeomID hf) {
  dReal aabb[6];
  dGeomGetAABB(hf, aabb);
  double t0 = 0.0, t1 = q.best;
  if (!clipToBox(q.origin, q.dir, aabb, t0, t1)) return;
  for (double t = t0; t < t1; t += kSegment) {
    const double len = std::min(kSegment, t1 - t) + 1e-9;  // a hair of overlap at the joints
    const Eigen::Vector3d o = q.origin + t * q.dir;
    dGeomRaySet(q.segment, o.x(), o.y(), o.z(), q.dir.x(), q.dir.y(), q.dir.z());
    dGeomRaySetLength(q.segment, len);
    double d = 0.0;
    if (nearestHit(q.segment, hf, d)) {
      if (t + d < q.best) {
        q.best = t + d;
        q.hit = true;
      }
      return;
    }
  }
}

void castCallback(void* data, dGeomID a, dGeomID b) {
  auto* q = static_cast<CastQuery*>(data);
  dGeomID other = a == q->ray ? b : a;
  if (dGeomIsSpace(other)) {
    dSpaceCollide2(q->ray, other, data, &castCallback);
    return;
  }
  if (dGeomGetClass(other) == dHeightfieldClass) {
    castHeightfield(*q, other);
    return;
  }
  double d = 0.0;
  if (nearestHit(q->ray, other, d) && d < q->best) {
    q->best = d;
    q->hit = true;
  }
}

// splitmix64: decorrelates the simulation seed per sensor (the robot's noise uses the seed
// itself, so the two streams never coincide).
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::vector<Eigen::Vector3d> rayDirections(const RangeSensorSpec& s) {
  std::vector<Eigen::Vector3d> dirs;
  dirs.reserve(static_cast<size_t>(s.rayCount()));
  if (s.kind == RangeSensorKind::Laser) {
    const int n = s.rayCount();
    // Centred fan: the rays span (n - 1) * resolution, symmetric about the x axis.
    const double first = -0.5 * (n - 1) * s.resolution_deg * kDeg;
    for (int i = 0; i < n; ++i) {
      const double a = first + i * s.resolution_deg * kDeg;
      dirs.emplace_back(std::cos(a), std::sin(a), 0.0);
    }
    return dirs;
  }
  // Pinhole camera through pixel centres; image u to the right (-y), v downwards (-z).
  const double fx = 0.5 * s.width / std::tan(0.5 * s.fov_h_deg * kDeg);
  const double fy = 0.5 * s.height / std::tan(0.5 * s.fov_v_deg * kDeg);
  for (int v = 0; v < s.height; ++v) {
    for (int u = 0; u < s.width; ++u) {
      const double y = -(u + 0.5 - 0.5 * s.width) / fx;
      const double z = -(v + 0.5 - 0.5 * s.height) / fy;
      dirs.push_back(Eigen::Vector3d(1.0, y, z).normalized());
    }
  }
  return dirs;
}

}  // namespace

TerrainRayCaster::TerrainRayCaster(const World& world) : space_(world.terrainSpace()) {
  ray_ = dCreateRay(nullptr, 1.0);  // in no space: it never takes part in the physics step
  dGeomRaySetClosestHit(ray_, 1);
  segment_ = dCreateRay(nullptr, 1.0);
  dGeomRaySetClosestHit(segment_, 1);
}

TerrainRayCaster::~TerrainRayCaster() {
  dGeomDestroy(ray_);
  dGeomDestroy(segment_);
}

std::optional<double> TerrainRayCaster::cast(const Eigen::Vector3d& origin,
                                             const Eigen::Vector3d& dir, double max_range) const {
  dGeomRaySet(ray_, origin.x(), origin.y(), origin.z(), dir.x(), dir.y(), dir.z());
  dGeomRaySetLength(ray_, max_range);
  CastQuery q{ray_, segment_, origin, dir, max_range};
  dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(space_), &q, &castCallback);
  if (!q.hit) return std::nullopt;
  return q.best;
}

size_t RangeScan::hits() const {
  return static_cast<size_t>(std::count(hit.begin(), hit.end(), uint8_t{1}));
}

RangeSensor::RangeSensor(const RangeSensorSpec& spec, int index, uint64_t seed)
    : spec_(spec),
      index_(index),
      dirs_(rayDirections(spec)),
      rng_(mix(seed ^ mix(0x52414E4745ULL + static_cast<uint64_t>(index)))) {}

double RangeSensor::tiltAt(double t) const {
  if (!spec_.tilting()) return spec_.tilt_min_deg * kDeg;
  double phase = std::fmod(t * spec_.tilt_rate_hz, 1.0);
  if (phase < 0.0) phase += 1.0;
  const double up_down = phase < 0.5 ? 2.0 * phase : 2.0 - 2.0 * phase;  // triangle 0..1..0
  return (spec_.tilt_min_deg + (spec_.tilt_max_deg - spec_.tilt_min_deg) * up_down) * kDeg;
}

Eigen::Isometry3d RangeSensor::pose(const Eigen::Isometry3d& link_in_world, double t) const {
  Eigen::Isometry3d p = link_in_world * spec_.mount;
  const double tilt = tiltAt(t);
  if (tilt != 0.0) p.rotate(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()));
  return p;
}

RangeScan RangeSensor::scan(const TerrainRayCaster& caster, const Eigen::Isometry3d& link_in_world,
                            double t) {
  RangeScan s;
  s.sensor = index_;
  s.name = spec_.name;
  s.time_s = t;
  s.tilt_rad = tiltAt(t);
  s.pose = pose(link_in_world, t);
  const size_t n = dirs_.size();
  s.points.resize(n);
  s.range.resize(n);
  s.hit.assign(n, 0);
  const Eigen::Vector3d origin = s.pose.translation();
  const Eigen::Matrix3d rot = s.pose.linear();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d dir = rot * dirs_[i];
    const double gauss = normal_(rng_);
    const bool dropped = uniform_(rng_) < spec_.dropout;
    const std::optional<double> d = caster.cast(origin, dir, spec_.max_range_m);
    double r = spec_.max_range_m;
    if (d && *d >= spec_.min_range_m && !dropped) {
      const double sigma = spec_.noise_sigma_m + spec_.noise_sigma_per_m * *d;
      r = std::max(0.0, *d + sigma * gauss);
      s.hit[i] = 1;
    }
    s.range[i] = static_cast<float>(r);
    s.points[i] = origin + r * dir;
  }
  return s;
}

RangeSensors::RangeSensors(Simulation& sim, uint64_t seed) : sim_(sim), caster_(sim.world()) {
  const auto& specs = sim.robotDescription().range_sensors;
  for (size_t i = 0; i < specs.size(); ++i) {
    sensors_.emplace_back(specs[i], static_cast<int>(i), seed);
  }
  next_.assign(sensors_.size(), 0);
}

int RangeSensors::find(const std::string& name) const {
  for (size_t i = 0; i < sensors_.size(); ++i) {
    if (sensors_[i].spec().name == name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::Isometry3d RangeSensors::linkPose(int link) const {
  const BaseState b = sim_.robot().groundTruth();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = b.position;
  base.linear() = b.orientation.toRotationMatrix();
  if (link == sim_.robotDescription().base_link) return base;
  return base * sim_.robotDescription().linkPoses(sim_.robot().trueJointPositions())[link];
}

RangeScan RangeSensors::scanNow(size_t i) {
  RangeSensor& s = sensors_[i];
  return s.scan(caster_, linkPose(s.spec().link), sim_.time());
}

std::vector<RangeScan> RangeSensors::poll() {
  std::vector<RangeScan> out;
  const double t = sim_.time();
  for (size_t i = 0; i < sensors_.size(); ++i) {
    const double period = 1.0 / sensors_[i].spec().rate_hz;
    // Half a microsecond of slack: the step count times the step is not exact in binary.
    if (t + 5e-7 < static_cast<double>(next_[i]) * period) continue;
    out.push_back(scanNow(i));
    next_[i] = static_cast<long long>(std::floor((t + 5e-7) / period)) + 1;
  }
  return out;
}

}  // namespace ebba::sim
