// TrackSpec: an obstacle course read from a track YAML file (thesis 4.4.1): start pose, bounds,
// the path to follow, the ground, the obstacle elements and the scoring limits of 5.3.1.
// The format is documented in resources/tracks/README.md.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/yaml_reader.h"
#include "sim/snapshot.h"

namespace ebba::sim {

struct StartPose {
  double x = 0.0, y = 0.0, yaw_deg = 0.0;
};

// Leaving the bounds fails a run.
struct TrackBounds {
  double x_min = -1.0, x_max = 1.0, y_min = -1.0, y_max = 1.0;
  bool contains(double x, double y) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
  }
};

// Contact parameters of the ground plane; elements use them too unless they set their own mu.
// The normal softness is a spring-damper (ERP 0.2 and CFM 1e-5 at a 1 ms step by default).
struct GroundSpec {
  double mu = 1.0;
  double stiffness = 2e7;  // N/m
  double damping = 8e4;    // N s/m
};

// Normalization limits of the run scores (thesis 5.3.1) that belong to the track, each as
// [value scoring 100%, value scoring 0%]; values in between score linearly. The efficiency
// limits (energy per metre, mean power) belong to the robot: RobotDescription::scoring.
struct ScoringLimits {
  std::array<double, 2> accuracy_m{0.1, 0.5};          // mean distance to the path
  std::array<double, 2> stability_dsa_deg{30.0, 0.0};  // mean dynamic stability angle

  // Score in [0, 1] of `value` between limits [best, worst] (either order).
  static double normalize(double value, const std::array<double, 2>& best_worst);
};

// ---- Elements. Units m and degrees; x forward, y left, z up. "u" is the element's own forward
// direction (yaw_deg about z), "v" its left. ----

struct BoxElement {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;  // R = Rz(yaw) Ry(pitch) Rx(roll)
};

// An incline rising from the ground at `start` along yaw, then an optional flat plateau and an
// optional incline back down to the ground.
struct RampElement {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double yaw_deg = 0.0;
  double angle_deg = 15.0;
  double length = 1.0;  // horizontal length of the incline
  double width = 1.0;
  double plateau = 0.0;
  double descent_angle_deg = 0.0;  // 0: no descent
  double topHeight() const;
};

// A raised platform whose edge (riser) is centred at `start`; it extends `length` along yaw.
struct StepElement {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double yaw_deg = 0.0;
  double height = 0.1, length = 1.0, width = 1.0;
};

// A flight of `count` steps whose first riser is centred at `start`, ascending along yaw; the
// top tread is extended by `top`; `descend` adds the mirrored flight down after it.
struct StairsElement {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double yaw_deg = 0.0;
  int count = 1;
  double rise = 0.1, run = 0.3, width = 1.0, top = 0.0;
  bool descend = false;
};

enum class RailOrientation { Across, Along };

// Parallel bars on the ground, from `start` along yaw. Across: each rail lies perpendicular to
// yaw, `length` long, rails `spacing` apart along yaw (first rail's near face at start). Along:
// rails lie along yaw from start, `spacing` apart sideways, centred on start.
struct RailsElement {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double yaw_deg = 0.0;
  double length = 1.0;
  int count = 2;
  double spacing = 0.5, rail_width = 0.07, height = 0.05;
  RailOrientation orientation = RailOrientation::Across;
};

// A grid of bricks (one box per cell) centred at `center`; nx cells along yaw, ny across. Cell
// heights are random in [min_height, max_height] (seeded) or fixed. `incline_deg` tilts the
// whole field about its lateral axis (its lowest edge on `base`), like the second DRC brick field.
// Every brick is solid down to the ground (supports under tilted bricks).
struct SteppingFieldElement {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double yaw_deg = 0.0;
  int nx = 1, ny = 1;
  double cell_size = 0.39, gap = 0.0;
  double min_height = 0.1, max_height = 0.1;
  std::uint32_t seed = 0;
  double incline_deg = 0.0;
  double base = 0.0;  // height of the surface the bricks stand on (lowest edge)
  // Brick heights, nx * ny, index i * ny + j (i along yaw, j across); deterministic per seed.
  std::vector<double> cellHeights() const;
};

enum class HeightfieldKind { Hill, Noise, Gravel, File };

// A height grid over a rectangle, procedural or from a CSV file. Heights are generated (or read)
// when the track is loaded and stored here: ny rows (along v, row 0 at the -v edge) of nx samples
// (along u, sample 0 at the -u edge), relative to `base`.
struct HeightfieldElement {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double yaw_deg = 0.0;
  Eigen::Vector2d size = Eigen::Vector2d::Ones();
  double resolution = 0.05;
  HeightfieldKind kind = HeightfieldKind::Hill;
  double amplitude = 0.0, sigma = 0.0, feature_size = 0.0;
  std::uint32_t seed = 0;
  std::string file;  // resolved path, kind File
  double base = 0.0;
  int nx = 0, ny = 0;
  std::vector<double> heights;
  double dx() const { return size.x() / (nx - 1); }
  double dy() const { return size.y() / (ny - 1); }
  double height(int ix, int iy) const { return heights[static_cast<size_t>(iy) * nx + ix]; }
};

using ElementShape = std::variant<BoxElement, RampElement, StepElement, StairsElement, RailsElement,
                                  SteppingFieldElement, HeightfieldElement>;

struct TrackElement {
  std::string type;  // the YAML type name
  std::string name;  // optional label
  int line = 0;      // line in the track file
  std::optional<double> mu;
  std::optional<Color> color;
  ElementShape shape;
};

struct TrackSpec {
  std::string file;  // where it was read from
  std::string name;
  std::string description;
  StartPose start;
  TrackBounds bounds;
  std::vector<Eigen::Vector2d> path;  // at least 2 points
  GroundSpec ground;
  std::vector<TrackElement> elements;
  ScoringLimits scoring;

  double pathLength() const;
};

// Read and validate a track file (a shipped track: resolve the name with ebba::resolveTrackFile
// first). Throws ebba::InputError naming the file, the line and the field.
TrackSpec loadTrack(const std::string& file);
// The same from a parsed document (tests); relative heightfield files resolve against the
// directory of root.file().
TrackSpec loadTrack(const YamlNode& root);

// The element type names, in documentation order.
const std::vector<std::string>& trackElementTypes();

}  // namespace ebba::sim
