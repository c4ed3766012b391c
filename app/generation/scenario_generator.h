// ScenarioGenerator: the scenario generator of the automated behavior evaluation (thesis 4.4.2,
// Figure 4.7): procedural scenes (flat, slopes, steps, rough fields, block fields, each seeded
// and named) that put the robot into distinct state contexts Z_s while a behavior is evaluated.
// The scenarios YAML format is documented in resources/generation/README.md.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/yaml_reader.h"
#include "sim/track.h"

namespace ebba::app {

// One generated scene: its name (unique in the file, e.g. "slope10", "step0.1", "rough0.04-s1")
// and the track YAML it is built from.
struct GeneratedScene {
  std::string name;
  std::string kind;
  std::string track_yaml;
  int line = 0;  // of its entry in the scenarios file
};

class ScenarioGenerator {
 public:
  // Reads and validates a scenarios file; errors (InputError) name the file and line. Every
  // scene's track is built once here, so a bad parameter is reported before any evaluation.
  static ScenarioGenerator load(const std::string& file);
  static ScenarioGenerator fromYaml(const YamlNode& root);

  const std::vector<GeneratedScene>& scenes() const { return scenes_; }
  size_t count() const { return scenes_.size(); }
  // The track of scene i (parsed from its YAML; throws InputError if invalid).
  std::shared_ptr<const sim::TrackSpec> track(size_t i) const;
  double length() const { return length_; }
  double width() const { return width_; }

 private:
  std::vector<GeneratedScene> scenes_;
  double length_ = 10.0;  // run length of every scene ahead of the start (m)
  double width_ = 3.0;    // width of the obstacles (m)
};

}  // namespace ebba::app
