// BehaviorGenerator: the behavior generator of the automated behavior evaluation (thesis 4.4.2,
// Figure 4.7, Table 7.1): every combination of the variable parameters' values, optional noise.
// The grid YAML format is documented in resources/generation/README.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "control/behavior.h"
#include "control/velocity_helper.h"
#include "core/yaml_reader.h"

namespace ebba::app {

// One variable parameter of the grid and its values (within the schema's limits).
struct GridParameter {
  int index = 0;  // control::Param
  std::vector<double> values;
  double range = 0.0;  // the interval the noise is a share of (the values' span, or the limits')
  int line = 0;
};

struct BehaviorGrid {
  std::string file;
  std::vector<GridParameter> parameters;  // document order; the last one varies fastest
  double noise = 0.0;                     // share of each parameter's range, uniform +-noise
  control::Behavior base;                 // the fixed parameters
  std::string base_name = "default";
  // Step lengths and turn rate from the inverse of eq. 3.9, each grid behavior at each of these
  // velocities (empty: none, the step lengths are parameters like the others).
  std::vector<control::VelocityCommand> velocities;
  double evaluation_s = 20.0;  // simulated walking time per pair
  int warmup_cycles = 1;       // first evaluated cycles not stored
};

class BehaviorGenerator {
 public:
  // Hard limits of a grid file (resources/generation/README.md): the thesis' largest grid is
  // 3^8 = 6561 behaviors (Table 7.1); a count beyond these is a typo, not a plan, and would
  // otherwise allocate or loop for hours before the first pair is evaluated.
  static constexpr int kMaxValuesPerParameter = 1000;
  static constexpr long long kMaxBehaviors = 1000000;
  static constexpr int kMaxWarmupCycles = 100;

  BehaviorGenerator(BehaviorGrid grid, control::BehaviorSchema schema);

  // Reads and validates a grid file; errors (InputError) name the file and line.
  static BehaviorGenerator load(const std::string& file, const control::BehaviorSchema& schema);
  static BehaviorGenerator fromYaml(const YamlNode& root, const control::BehaviorSchema& schema);

  // The product of the values per parameter, times the number of velocities (if any).
  size_t count() const;
  // Behavior `i` of the grid (0 <= i < count()), with the noise of `seed`: the same seed and
  // index always give the same behavior, whatever else is generated. With several velocities
  // the first velocity's behaviors come first; the same combination of values has the same
  // noise at every velocity (and the first velocity's behaviors are those of a grid with that
  // velocity alone).
  control::Behavior behavior(size_t i, std::uint64_t seed) const;
  // All of them, in index order.
  std::vector<control::Behavior> behaviors(std::uint64_t seed) const;

  const BehaviorGrid& grid() const { return grid_; }
  const control::BehaviorSchema& schema() const { return schema_; }

 private:
  BehaviorGrid grid_;
  control::BehaviorSchema schema_;
};

// splitmix64: the seed mixer used for per-behavior and per-scene randomness.
std::uint64_t mixSeed(std::uint64_t x);
// FNV-1a 64 of a text, as 16 hex digits (stable across platforms and runs).
std::string hashHex(const std::string& text);

}  // namespace ebba::app
