#include "sim/track.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "core/number_text.h"
#include "core/units.h"
#include "sim/heightfield_generator.h"

namespace ebba::sim {

namespace {

const double kDeg = deg2rad(1.0);

// Hard limits (resources/tracks/README.md, "Limits"): a track is built into ODE geometry, and
// ODE asserts (aborts the process) on sizes it cannot normalize (a ramp of length 1e19), so
// every size, coordinate and count is bounded here, with the field named.
constexpr double kMaxCoordinate = 1000.0;  // m, |x|, |y|, |z| of every position and bound
constexpr double kMaxLength = 1000.0;      // m, every length, width, size, spacing
constexpr double kMaxHeight = 100.0;       // m, every height, rise, amplitude, base, ramp top
constexpr double kMaxAngle = 360.0;        // deg, |yaw|, |pitch|, |roll|
constexpr double kMinResolution = 0.005;   // m, heightfield sample spacing
constexpr double kMaxMu = 100.0;           // friction coefficient
constexpr double kMaxStiffness = 1e10;     // N/m, ground contact (steel on steel is ~1e9)
constexpr double kMaxDamping = 1e8;        // N s/m, ground contact
constexpr size_t kMaxElements = 10000;
constexpr size_t kMaxPathPoints = 100000;

std::string fmt(double v) {
  return formatDouble(v, 6);  // locale-independent
}

// ---- Field helpers: each names the field (with its line) when the value is wrong. ----

double positive(const YamlNode& n, const std::string& key, double max = kMaxLength) {
  const YamlNode v = n[key];
  const double d = v.asDouble();
  if (d <= 0.0) v.fail("must be positive, got " + fmt(d));
  if (d > max) v.fail("must be at most " + fmt(max) + ", got " + fmt(d));
  return d;
}
double positiveOr(const YamlNode& n, const std::string& key, double def, double max = kMaxLength) {
  return n.has(key) ? positive(n, key, max) : def;
}
double nonNegativeOr(const YamlNode& n, const std::string& key, double def,
                     double max = kMaxLength) {
  if (!n.has(key)) return def;
  const YamlNode v = n[key];
  const double d = v.asDouble();
  if (d < 0.0) v.fail("must not be negative, got " + fmt(d));
  if (d > max) v.fail("must be at most " + fmt(max) + ", got " + fmt(d));
  return d;
}
double angleOr(const YamlNode& n, const std::string& key) {
  if (!n.has(key)) return 0.0;
  const YamlNode v = n[key];
  const double d = v.asDouble();
  if (std::fabs(d) > kMaxAngle) v.fail("must be within [-360, 360] degrees, got " + fmt(d));
  return d;
}
double heightOr(const YamlNode& n, const std::string& key, double def) {
  if (!n.has(key)) return def;
  const YamlNode v = n[key];
  const double d = v.asDouble();
  if (std::fabs(d) > kMaxHeight) v.fail("must be within [-100, 100] m, got " + fmt(d));
  return d;
}
void coordinates(const YamlNode& v, const double* a, int count) {
  for (int i = 0; i < count; ++i) {
    if (std::fabs(a[i]) > kMaxCoordinate) {
      v.fail("coordinates must be within [-1000, 1000] m, got " + fmt(a[i]));
    }
  }
}
double rangedOr(const YamlNode& n, const std::string& key, double def, double lo, double hi) {
  if (!n.has(key)) return def;
  const YamlNode v = n[key];
  const double d = v.asDouble();
  if (d < lo || d > hi) v.fail("must be within [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(d));
  return d;
}
int countOf(const YamlNode& n, const std::string& key, int def, bool required) {
  if (!required && !n.has(key)) return def;
  const YamlNode v = n[key];
  const int c = v.asInt();
  if (c < 1) v.fail("must be at least 1, got " + std::to_string(c));
  if (c > 10000) v.fail("must be at most 10000, got " + std::to_string(c));
  return c;
}
Eigen::Vector2d vec2(const YamlNode& n, const std::string& key) {
  const auto a = n[key].asArray<2>();
  coordinates(n[key], a.data(), 2);
  return {a[0], a[1]};
}
Eigen::Vector3d vec3(const YamlNode& n, const std::string& key) {
  const auto a = n[key].asArray<3>();
  coordinates(n[key], a.data(), 3);
  return {a[0], a[1], a[2]};
}
std::uint32_t seedOf(const YamlNode& n) {
  if (!n.has("seed")) return 0;
  const YamlNode v = n["seed"];
  const double s = v.asDouble();
  if (s < 0 || s > 4294967295.0 || s != std::floor(s)) v.fail("must be an integer >= 0");
  return static_cast<std::uint32_t>(s);
}

// ---- Elements (fields documented in resources/tracks/README.md). ----

const std::vector<std::string> kCommon = {"type", "name", "mu", "color"};

std::vector<std::string> with(std::initializer_list<const char*> own) {
  std::vector<std::string> keys = kCommon;
  keys.insert(keys.end(), own.begin(), own.end());
  return keys;
}

BoxElement parseBox(const YamlNode& n) {
  n.requireKnownKeys(with({"center", "size", "yaw_deg", "pitch_deg", "roll_deg"}));
  BoxElement b;
  b.center = vec3(n, "center");
  b.size = vec3(n, "size");
  if ((b.size.array() <= 0.0).any()) n["size"].fail("all sizes must be positive");
  if ((b.size.array() > kMaxLength).any()) n["size"].fail("sizes must be at most 1000 m");
  b.yaw_deg = angleOr(n, "yaw_deg");
  b.pitch_deg = angleOr(n, "pitch_deg");
  b.roll_deg = angleOr(n, "roll_deg");
  return b;
}

RampElement parseRamp(const YamlNode& n) {
  n.requireKnownKeys(
      with({"start", "yaw_deg", "angle_deg", "length", "width", "plateau", "descent_angle_deg"}));
  RampElement r;
  r.start = vec2(n, "start");
  r.yaw_deg = angleOr(n, "yaw_deg");
  r.angle_deg = positive(n, "angle_deg");
  if (r.angle_deg > 60.0) n["angle_deg"].fail("must be at most 60, got " + fmt(r.angle_deg));
  r.length = positive(n, "length");
  r.width = positive(n, "width");
  r.plateau = nonNegativeOr(n, "plateau", 0.0);
  r.descent_angle_deg = rangedOr(n, "descent_angle_deg", 0.0, 0.0, 60.0);
  if (r.topHeight() > kMaxHeight) {
    n["length"].fail("the ramp would rise " + fmt(r.topHeight()) + " m, more than 100 m");
  }
  return r;
}

StepElement parseStep(const YamlNode& n) {
  n.requireKnownKeys(with({"start", "yaw_deg", "height", "length", "width"}));
  StepElement s;
  s.start = vec2(n, "start");
  s.yaw_deg = angleOr(n, "yaw_deg");
  s.height = positive(n, "height", kMaxHeight);
  s.length = positive(n, "length");
  s.width = positive(n, "width");
  return s;
}

StairsElement parseStairs(const YamlNode& n) {
  n.requireKnownKeys(with({"start", "yaw_deg", "count", "rise", "run", "width", "top", "descend"}));
  StairsElement s;
  s.start = vec2(n, "start");
  s.yaw_deg = angleOr(n, "yaw_deg");
  s.count = countOf(n, "count", 1, true);
  s.rise = positive(n, "rise", kMaxHeight);
  s.run = positive(n, "run");
  s.width = positive(n, "width");
  s.top = nonNegativeOr(n, "top", 0.0);
  if (s.count * s.rise > kMaxHeight) {
    n["count"].fail("the stairs would rise " + fmt(s.count * s.rise) + " m, more than 100 m");
  }
  if (s.count * s.run > kMaxLength) {
    n["count"].fail("the stairs would be " + fmt(s.count * s.run) + " m long, more than 1000 m");
  }
  s.descend = n.get("descend", false);
  return s;
}

RailsElement parseRails(const YamlNode& n) {
  n.requireKnownKeys(with(
      {"start", "yaw_deg", "length", "count", "spacing", "rail_width", "height", "orientation"}));
  RailsElement r;
  r.start = vec2(n, "start");
  r.yaw_deg = angleOr(n, "yaw_deg");
  r.length = positive(n, "length");
  r.count = countOf(n, "count", 2, false);
  r.spacing = positiveOr(n, "spacing", 0.5);
  r.rail_width = positiveOr(n, "rail_width", 0.07);
  r.height = positive(n, "height", kMaxHeight);
  if (r.count * r.spacing > kMaxLength) {
    n["count"].fail("the rails would span " + fmt(r.count * r.spacing) + " m, more than 1000 m");
  }
  const std::string o = n.get("orientation", "across");
  if (o == "across") {
    r.orientation = RailOrientation::Across;
  } else if (o == "along") {
    r.orientation = RailOrientation::Along;
  } else {
    n["orientation"].fail("must be 'across' or 'along', got '" + o + "'");
  }
  if (r.count > 1 && r.spacing <= r.rail_width) {
    n["spacing"].fail("must be larger than rail_width (rails would overlap)");
  }
  return r;
}

SteppingFieldElement parseSteppingField(const YamlNode& n) {
  n.requireKnownKeys(with({"center", "yaw_deg", "cells", "cell_size", "gap", "heights", "height",
                           "seed", "incline_deg", "base"}));
  SteppingFieldElement f;
  f.center = vec2(n, "center");
  f.yaw_deg = angleOr(n, "yaw_deg");
  const YamlNode cells = n["cells"];
  const auto c = cells.asArray<2>();
  if (c[0] < 1 || c[1] < 1 || c[0] != std::floor(c[0]) || c[1] != std::floor(c[1]) ||
      c[0] * c[1] > 10000) {
    cells.fail("must be two integers >= 1 (at most 10000 cells)");
  }
  f.nx = static_cast<int>(c[0]);
  f.ny = static_cast<int>(c[1]);
  f.cell_size = positiveOr(n, "cell_size", 0.39);
  f.gap = nonNegativeOr(n, "gap", 0.0);
  if (n.has("heights") == n.has("height")) {
    n.fail("a stepping_field needs either 'heights: [min, max]' (random) or 'height' (fixed)");
  }
  if (std::max(f.nx, f.ny) * (f.cell_size + f.gap) > kMaxLength) {
    cells.fail("the field would be more than 1000 m wide");
  }
  if (n.has("height")) {
    f.min_height = f.max_height = positive(n, "height", kMaxHeight);
  } else {
    const YamlNode h = n["heights"];
    const auto mm = h.asArray<2>();
    if (mm[0] < 0.0 || mm[1] <= 0.0 || mm[1] < mm[0] || mm[1] > kMaxHeight) {
      h.fail("must be [min, max] with 0 <= min <= max, max > 0 and at most 100 m");
    }
    f.min_height = mm[0];
    f.max_height = mm[1];
  }
  f.seed = seedOf(n);
  f.incline_deg = rangedOr(n, "incline_deg", 0.0, -45.0, 45.0);
  f.base = nonNegativeOr(n, "base", 0.0, kMaxHeight);
  return f;
}

HeightfieldElement parseHeightfield(const YamlNode& n) {
  HeightfieldElement h;
  const std::string kind = n["kind"].asString();
  if (kind == "hill") {
    h.kind = HeightfieldKind::Hill;
    n.requireKnownKeys(
        with({"center", "yaw_deg", "size", "resolution", "kind", "amplitude", "sigma", "base"}));
  } else if (kind == "noise" || kind == "gravel") {
    h.kind = kind == "noise" ? HeightfieldKind::Noise : HeightfieldKind::Gravel;
    n.requireKnownKeys(with({"center", "yaw_deg", "size", "resolution", "kind", "amplitude",
                             "feature_size", "seed", "base"}));
  } else if (kind == "file") {
    h.kind = HeightfieldKind::File;
    n.requireKnownKeys(with({"center", "yaw_deg", "size", "kind", "file", "base"}));
  } else {
    n["kind"].fail("unknown heightfield kind '" + kind + "' (known: hill, noise, gravel, file)");
  }
  h.center = vec2(n, "center");
  h.yaw_deg = angleOr(n, "yaw_deg");
  h.size = vec2(n, "size");
  if ((h.size.array() <= 0.0).any()) n["size"].fail("all sizes must be positive");
  h.base = heightOr(n, "base", 0.0);
  if (h.kind == HeightfieldKind::File) {
    const std::string f = n["file"].asString();
    std::filesystem::path p(f);
    if (p.is_relative()) p = std::filesystem::path(n.file()).parent_path() / p;
    h.file = p.string();
  } else {
    h.resolution = positiveOr(n, "resolution", 0.05);
    if (h.resolution < kMinResolution) {
      n["resolution"].fail("must be at least 0.005 m, got " + fmt(h.resolution));
    }
    const double samples = (h.size.x() / h.resolution + 1) * (h.size.y() / h.resolution + 1);
    if (samples > 4e6) {
      (n.has("resolution") ? n["resolution"] : n["size"])
          .fail("too fine: more than 4 million samples");
    }
    h.amplitude = positive(n, "amplitude", kMaxHeight);
    if (h.kind == HeightfieldKind::Hill) {
      h.sigma = positiveOr(n, "sigma", std::min(h.size.x(), h.size.y()) / 6.0);
    } else {
      h.feature_size = positiveOr(n, "feature_size", h.kind == HeightfieldKind::Noise ? 0.3 : 0.05);
      h.seed = seedOf(n);
    }
  }
  try {
    generateHeightfield(h);
  } catch (const InputError& e) {
    // Name the track file's line too: the grid file alone does not say who asked for it.
    throw InputError(
        e.file(), e.line(),
        e.reason() + " (heightfield of " + n.file() + ":" + std::to_string(n.line()) + ")");
  }
  return h;
}

// The element types: one row per alternative of ElementShape, in documentation order, the name
// beside its parser. A row missing for a new alternative fails to compile (the check below).
struct ElementType {
  const char* name;
  ElementShape (*parse)(const YamlNode&);
};
constexpr std::array<ElementType, std::variant_size_v<ElementShape>> kElementTypes = {{
    {"box", [](const YamlNode& n) -> ElementShape { return parseBox(n); }},
    {"ramp", [](const YamlNode& n) -> ElementShape { return parseRamp(n); }},
    {"step", [](const YamlNode& n) -> ElementShape { return parseStep(n); }},
    {"stairs", [](const YamlNode& n) -> ElementShape { return parseStairs(n); }},
    {"rails", [](const YamlNode& n) -> ElementShape { return parseRails(n); }},
    {"stepping_field", [](const YamlNode& n) -> ElementShape { return parseSteppingField(n); }},
    {"heightfield", [](const YamlNode& n) -> ElementShape { return parseHeightfield(n); }},
}};
constexpr bool everyRowFilled() {
  for (const auto& t : kElementTypes) {
    if (t.name == nullptr || t.parse == nullptr) return false;
  }
  return true;
}
static_assert(everyRowFilled(), "kElementTypes needs a row for every ElementShape alternative");
const std::array<ElementType, std::variant_size_v<ElementShape>>& elementTypeTable() {
  return kElementTypes;
}

TrackElement parseElement(const YamlNode& n) {
  if (!n.isMap()) n.fail("an element must be a map with a 'type'");
  TrackElement e;
  e.line = n.line();
  const YamlNode type = n["type"];
  e.type = type.asString();
  e.name = n.get("name", "");
  if (n.has("mu")) {
    const double mu = n["mu"].asDouble();
    if (mu < 0.0 || mu > kMaxMu) n["mu"].fail("must be within [0, 100], got " + fmt(mu));
    e.mu = mu;
  }
  if (n.has("color")) {
    const YamlNode cn = n["color"];
    const auto c = cn.asArray<3>();
    for (double v : c) {
      if (v < 0.0 || v > 1.0) cn.fail("colour components must be within [0, 1]");
    }
    e.color =
        Color{static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]), 1.0f};
  }
  const ElementType* kind = nullptr;
  for (const auto& t : elementTypeTable()) {
    if (e.type == t.name) kind = &t;
  }
  if (!kind) {
    std::string known;
    for (const auto& t : trackElementTypes()) known += (known.empty() ? "" : ", ") + t;
    type.fail("unknown element type '" + e.type + "' (known: " + known + ")");
  }
  e.shape = kind->parse(n);
  return e;
}

std::array<double, 2> limits(const YamlNode& n) {
  const auto a = n.asArray<2>();
  if (a[0] == a[1]) n.fail("the two limits must differ (100% and 0% values)");
  if (a[0] < 0.0 || a[1] < 0.0) n.fail("limits must not be negative");
  return {a[0], a[1]};
}

ScoringLimits parseScoring(const YamlNode& n) {
  // The energy a robot spends per metre (and its mean power) is the robot's, not the track's: a
  // table of robot names here silently gave an unlisted robot another robot's limits.
  for (const char* moved : {"efficiency_wh_per_m", "power_w"}) {
    if (n.has(moved)) {
      n[moved].fail(std::string("efficiency limits belong to the robot: set 'scoring: ") + moved +
                    ": [100 %, 0 %]' in the robot's robot.yaml (resources/robots/README.md)");
    }
  }
  n.requireKnownKeys({"accuracy_m", "stability_dsa_deg"});
  ScoringLimits s;
  if (n.has("accuracy_m")) s.accuracy_m = limits(n["accuracy_m"]);
  if (n.has("stability_dsa_deg")) s.stability_dsa_deg = limits(n["stability_dsa_deg"]);
  return s;
}

}  // namespace

double ScoringLimits::normalize(double value, const std::array<double, 2>& best_worst) {
  const double best = best_worst[0], worst = best_worst[1];
  if (best == worst) return value == best ? 1.0 : 0.0;
  return std::clamp((value - worst) / (best - worst), 0.0, 1.0);
}

double RampElement::topHeight() const {
  return std::tan(angle_deg * kDeg) * length;
}

std::vector<double> SteppingFieldElement::cellHeights() const {
  std::vector<double> h(static_cast<size_t>(nx) * ny, max_height);
  if (max_height > min_height) {
    std::mt19937 rng(seed);  // own generator: deterministic, independent of ODE's
    for (double& v : h) v = min_height + (max_height - min_height) * uniform01(rng());
  }
  return h;
}

double TrackSpec::pathLength() const {
  double l = 0.0;
  for (size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

const std::vector<std::string>& trackElementTypes() {
  static const std::vector<std::string> types = [] {
    std::vector<std::string> t;
    for (const auto& row : elementTypeTable()) t.push_back(row.name);
    return t;
  }();
  return types;
}

TrackSpec loadTrack(const std::string& file) {
  return loadTrack(YamlNode::loadFile(file));
}

TrackSpec loadTrack(const YamlNode& root) {
  if (!root.isMap()) root.fail("a track file must be a map (name, start, bounds, path, ...)");
  root.requireKnownKeys(
      {"name", "description", "start", "bounds", "path", "ground", "elements", "scoring"});
  TrackSpec t;
  t.file = root.file();
  t.name = root["name"].asString();
  t.description = root.get("description", "");

  const YamlNode start = root["start"];
  start.requireKnownKeys({"x", "y", "yaw_deg"});
  t.start.x = start["x"].asDouble();
  t.start.y = start["y"].asDouble();
  t.start.yaw_deg = angleOr(start, "yaw_deg");

  const YamlNode bounds = root["bounds"];
  bounds.requireKnownKeys({"x", "y"});
  const auto bx = bounds["x"].asArray<2>();
  const auto by = bounds["y"].asArray<2>();
  coordinates(bounds["x"], bx.data(), 2);
  coordinates(bounds["y"], by.data(), 2);
  if (bx[0] >= bx[1]) bounds["x"].fail("must be [min, max] with min < max");
  if (by[0] >= by[1]) bounds["y"].fail("must be [min, max] with min < max");
  t.bounds = {bx[0], bx[1], by[0], by[1]};
  if (!t.bounds.contains(t.start.x, t.start.y)) start.fail("the start lies outside the bounds");

  const YamlNode path = root["path"];
  if (!path.isSequence()) path.fail("expected a list of [x, y] points");
  if (path.size() < 2) {
    path.fail("the path needs at least 2 points, got " + std::to_string(path.size()));
  }
  if (path.size() > kMaxPathPoints) path.fail("the path has more than 100000 points");
  for (size_t i = 0; i < path.size(); ++i) {
    const YamlNode p = path.at(i);
    const auto xy = p.asArray<2>();
    if (!t.bounds.contains(xy[0], xy[1])) p.fail("path point lies outside the bounds");
    if (!t.path.empty() && (Eigen::Vector2d(xy[0], xy[1]) - t.path.back()).norm() < 1e-9) {
      p.fail("repeats the previous path point");
    }
    t.path.emplace_back(xy[0], xy[1]);
  }

  if (root.has("ground")) {
    const YamlNode g = root["ground"];
    // ERP and CFM would change their meaning with the physics step.
    for (const char* old : {"soft_erp", "soft_cfm"}) {
      if (g.has(old)) {
        g[old].fail("is a per-step value; give stiffness (N/m) and damping (N s/m) instead");
      }
    }
    g.requireKnownKeys({"mu", "stiffness", "damping"});
    t.ground.mu = nonNegativeOr(g, "mu", 1.0, kMaxMu);
    t.ground.stiffness = positiveOr(g, "stiffness", t.ground.stiffness, kMaxStiffness);
    t.ground.damping = nonNegativeOr(g, "damping", t.ground.damping, kMaxDamping);
  }

  if (root.has("elements")) {
    const YamlNode elements = root["elements"];
    if (!elements.isSequence()) elements.fail("expected a list of elements");
    if (elements.size() > kMaxElements) elements.fail("more than 10000 elements");
    for (size_t i = 0; i < elements.size(); ++i) t.elements.push_back(parseElement(elements.at(i)));
  }
  if (root.has("scoring")) t.scoring = parseScoring(root["scoring"]);
  return t;
}

}  // namespace ebba::sim
