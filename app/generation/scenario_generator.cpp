#include "app/generation/scenario_generator.h"
#include "core/number_text.h"
#include "core/units.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace ebba::app {
namespace {

std::string fmt(double v) {
  return formatDouble(v, 6);  // "%g" without the locale (LANG=de_DE would write "0,5")
}

struct SceneFrame {
  double length, width, approach, mu;
};

// The common part of every scene's track: the robot starts at the origin facing +x, the
// obstacle begins `approach` ahead and runs `length` from the start.
std::string trackHead(const std::string& name, const std::string& description,
                      const SceneFrame& f) {
  std::ostringstream o;
  const double half = f.width / 2.0 + 1.0;
  o << "name: " << name << "\n"
    << "description: \"" << description << "\"\n"
    << "start: {x: 0, y: 0, yaw_deg: 0}\n"
    << "bounds: {x: [-3, " << fmt(f.length + 1.0) << "], y: [" << fmt(-half) << ", " << fmt(half)
    << "]}\n"
    << "path:\n  - [0, 0]\n  - [" << fmt(f.length) << ", 0]\n"
    << "ground: {mu: " << fmt(f.mu) << "}\n";
  return o.str();
}

std::vector<int> readSeeds(const YamlNode& e) {
  std::vector<int> seeds;
  if (!e.has("seeds")) return {0};
  const YamlNode s = e["seeds"];
  if (!s.isSequence() || s.size() == 0) s.fail("'seeds' is a non-empty list of integers");
  for (size_t i = 0; i < s.size(); ++i) {
    const int v = s.at(i).asInt();
    if (v < 0) s.at(i).fail("a seed must be >= 0");
    if (std::find(seeds.begin(), seeds.end(), v) != seeds.end()) s.at(i).fail("seed twice");
    seeds.push_back(v);
  }
  return seeds;
}

std::vector<double> readPositiveList(const YamlNode& e, const char* key, double max,
                                     const char* what) {
  const YamlNode n = e[key];
  if (!n.isSequence() || n.size() == 0) n.fail(std::string("'") + key + "' is a non-empty list");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const double v = n.at(i).asDouble();
    if (!(v > 0.0 && v <= max)) {
      n.at(i).fail(std::string(what) + " must be in (0, " + fmt(max) + "], got " + fmt(v));
    }
    if (std::find(out.begin(), out.end(), v) != out.end()) n.at(i).fail("value twice");
    out.push_back(v);
  }
  return out;
}

void expandEntry(const YamlNode& e, const SceneFrame& frame0, std::vector<GeneratedScene>* out) {
  if (!e.isMap()) e.fail("a scenario is a map with a 'kind'");
  const std::string kind = e["kind"].asString();
  SceneFrame f = frame0;
  f.approach = e.get("approach", 1.0);
  if (!(f.approach >= 0.0 && f.approach < f.length)) {
    e["approach"].fail("approach must be in [0, length)");
  }
  f.mu = e.get("mu", 1.0);
  if (!(f.mu > 0.0)) e["mu"].fail("mu must be positive");
  const double run = f.length - f.approach;
  // A scene of other friction is another scene: its name says so ("flat-mu0.4").
  const std::string muTag = f.mu != 1.0 ? "-mu" + fmt(f.mu) : "";
  auto add = [&](const std::string& base, const std::string& description,
                 const std::string& elements) {
    const std::string name = base + muTag;
    const std::string text = description + (muTag.empty() ? "" : ", friction " + fmt(f.mu));
    out->push_back({name, kind, trackHead(name, text, f) + "elements:\n" + elements, e.line()});
  };
  std::ostringstream el;
  if (kind == "flat") {
    e.requireKnownKeys({"kind", "mu", "approach"});
    add("flat", "generated: flat ground", "  []\n");
  } else if (kind == "slope") {
    e.requireKnownKeys({"kind", "mu", "approach", "angles_deg"});
    for (double a : readPositiveList(e, "angles_deg", 45.0, "a slope angle (deg)")) {
      std::ostringstream s;
      s << "  - {type: ramp, start: [" << fmt(f.approach) << ", 0], angle_deg: " << fmt(a)
        << ", length: " << fmt(run) << ", width: " << fmt(f.width) << ", plateau: 1.0}\n";
      add("slope" + fmt(a), "generated: a " + fmt(a) + " deg slope ahead", s.str());
    }
  } else if (kind == "descent") {
    // Ground falling ahead (a negative slope_x of the context, 3.5; the indoor course's 20 and
    // 35 deg descents): the robot starts on a platform that ends `approach` ahead, where a ramp
    // of the angle runs down to the ground over at most 3 m.
    e.requireKnownKeys({"kind", "mu", "approach", "angles_deg"});
    for (double a : readPositiveList(e, "angles_deg", 45.0, "a descent angle (deg)")) {
      const double down = std::min(run, 3.0);
      const double h = down * std::tan(deg2rad(a));
      std::ostringstream s;
      s << "  - {type: step, start: [-3, 0], height: " << fmt(h)
        << ", length: " << fmt(3.0 + f.approach) << ", width: " << fmt(f.width) << "}\n"
        << "  - {type: ramp, start: [" << fmt(f.approach + down)
        << ", 0], yaw_deg: 180, angle_deg: " << fmt(a) << ", length: " << fmt(down)
        << ", width: " << fmt(f.width) << "}\n";
      add("descent" + fmt(a), "generated: a " + fmt(a) + " deg descent ahead", s.str());
    }
  } else if (kind == "step") {
    e.requireKnownKeys({"kind", "mu", "approach", "heights"});
    for (double h : readPositiveList(e, "heights", 0.5, "a step height (m)")) {
      std::ostringstream s;
      s << "  - {type: step, start: [" << fmt(f.approach) << ", 0], height: " << fmt(h)
        << ", length: " << fmt(run) << ", width: " << fmt(f.width) << "}\n";
      add("step" + fmt(h), "generated: a " + fmt(h) + " m step ahead", s.str());
    }
  } else if (kind == "cross_slope") {
    // Ground that falls to the side of the walking direction (slope_y of the context, 3.5): a
    // plane rolled by the angle under the whole scene, the robot starting on it. Its lower edge
    // stays 2 cm above the ground plane, so the robot only ever touches the rolled plane.
    e.requireKnownKeys({"kind", "mu", "angles_deg"});
    for (double a : readPositiveList(e, "angles_deg", 30.0, "a cross-slope angle (deg)")) {
      const double r = deg2rad(a);
      const double top = 0.5 * f.width * std::tan(r) + 0.02;  // top surface on the path
      const double thick = 2.0 * top + 0.1;
      const double zc = top - 0.5 * thick / std::cos(r);
      std::ostringstream s;
      s << "  - {type: box, center: [" << fmt(0.5 * (f.length - 2.0)) << ", 0, " << fmt(zc)
        << "], size: [" << fmt(f.length + 2.0) << ", " << fmt(f.width / std::cos(r) + 0.2) << ", "
        << fmt(thick) << "], roll_deg: " << fmt(a) << "}\n";
      add("cross" + fmt(a), "generated: a " + fmt(a) + " deg cross slope", s.str());
    }
  } else if (kind == "rough" || kind == "gravel") {
    e.requireKnownKeys({"kind", "mu", "approach", "amplitude", "feature_size", "seeds"});
    const double amp = e["amplitude"].asDouble();
    if (!(amp > 0.0 && amp <= 0.3)) e["amplitude"].fail("amplitude must be in (0, 0.3] m");
    const double feature = e.get("feature_size", kind == "rough" ? 0.3 : 0.05);
    if (!(feature > 0.0)) e["feature_size"].fail("feature_size must be positive");
    // The field starts behind the robot, so that it stands in it from the first cycle.
    const double x0 = -1.0, x1 = f.length;
    const std::string tag = kind + fmt(amp) + (e.has("feature_size") ? "f" + fmt(feature) : "");
    for (int seed : readSeeds(e)) {
      std::ostringstream s;
      s << "  - {type: heightfield, kind: " << (kind == "rough" ? "noise" : "gravel")
        << ", center: [" << fmt(0.5 * (x0 + x1)) << ", 0], size: [" << fmt(x1 - x0) << ", "
        << fmt(f.width) << "], amplitude: " << fmt(amp) << ", feature_size: " << fmt(feature)
        << ", seed: " << seed << "}\n";
      add(tag + "-s" + std::to_string(seed),
          "generated: " + kind + " terrain up to " + fmt(amp) + " m, seed " + std::to_string(seed),
          s.str());
    }
  } else if (kind == "blocks") {
    e.requireKnownKeys({"kind", "mu", "approach", "heights", "cell_size", "seeds"});
    const auto h = e["heights"].asDoubles(2);
    if (!(h[0] > 0.0 && h[0] <= h[1] && h[1] <= 0.3)) {
      e["heights"].fail("heights [min, max] need 0 < min <= max <= 0.3 m");
    }
    const double cell = e.get("cell_size", 0.3);
    if (!(cell >= 0.05 && cell <= 1.0)) e["cell_size"].fail("cell_size must be in [0.05, 1] m");
    const int nx = std::max(1, static_cast<int>(std::floor(run / cell)));
    const int ny = std::max(1, static_cast<int>(std::floor(f.width / cell)));
    for (int seed : readSeeds(e)) {
      std::ostringstream s;
      s << "  - {type: stepping_field, center: [" << fmt(f.approach + 0.5 * nx * cell)
        << ", 0], cells: [" << nx << ", " << ny << "], cell_size: " << fmt(cell) << ", heights: ["
        << fmt(h[0]) << ", " << fmt(h[1]) << "], seed: " << seed << "}\n";
      add("blocks" + fmt(h[0]) + "-" + fmt(h[1]) + "-s" + std::to_string(seed),
          "generated: a field of blocks " + fmt(h[0]) + " to " + fmt(h[1]) + " m high, seed " +
              std::to_string(seed),
          s.str());
    }
  } else {
    e["kind"].fail("unknown scenario kind '" + kind +
                   "' (flat, slope, descent, cross_slope, step, rough, gravel, blocks)");
  }
}

}  // namespace

ScenarioGenerator ScenarioGenerator::load(const std::string& file) {
  return fromYaml(YamlNode::loadFile(file));
}

ScenarioGenerator ScenarioGenerator::fromYaml(const YamlNode& root) {
  if (!root.isMap()) root.fail("a scenarios file is a map (scenarios, length, width)");
  root.requireKnownKeys({"description", "scenarios", "length", "width"});
  ScenarioGenerator g;
  g.length_ = root.get("length", 10.0);
  if (!(g.length_ >= 2.0 && g.length_ <= 100.0))
    root["length"].fail("length must be in [2, 100] m");
  g.width_ = root.get("width", 3.0);
  if (!(g.width_ >= 1.0 && g.width_ <= 20.0)) root["width"].fail("width must be in [1, 20] m");
  const YamlNode list = root["scenarios"];
  if (!list.isSequence() || list.size() == 0) list.fail("'scenarios' is a non-empty list");
  const SceneFrame frame{g.length_, g.width_, 1.0, 1.0};
  for (size_t i = 0; i < list.size(); ++i) expandEntry(list.at(i), frame, &g.scenes_);
  std::set<std::string> names;
  for (const auto& s : g.scenes_) {
    if (!names.insert(s.name).second) {
      throw InputError(root.file(), s.line, "scenario '" + s.name + "' is generated twice");
    }
  }
  // Build every track once: a parameter the track format refuses is reported here.
  for (size_t i = 0; i < g.scenes_.size(); ++i) {
    try {
      g.track(i);
    } catch (const InputError& err) {
      throw InputError(root.file(), g.scenes_[i].line,
                       "scenario '" + g.scenes_[i].name + "' builds no valid track: " + err.what());
    }
  }
  return g;
}

std::shared_ptr<const sim::TrackSpec> ScenarioGenerator::track(size_t i) const {
  const GeneratedScene& s = scenes_.at(i);
  return std::make_shared<const sim::TrackSpec>(
      sim::loadTrack(YamlNode::loadString(s.track_yaml, "scenario:" + s.name)));
}

}  // namespace ebba::app
