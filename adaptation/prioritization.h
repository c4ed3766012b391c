// Prioritization: the performance prioritization w (thesis 1.2, one weight per performance
// feature) and the state context weights w_z (eq. 5.4), with the thesis' presets and YAML files.
#pragma once

#include <string>
#include <vector>

#include "adaptation/features.h"
#include "core/yaml_reader.h"

namespace ebba::adaptation {

struct Prioritization {
  std::string name;  // the preset's name or the file it came from
  Performance w{};
  Context w_z{1.0, 1.0, 1.0, 1.0};  // thesis 5.2: "a unit vector"

  // The presets:
  //  path_following  Table 5.2: w_vel [0.8, 0.2, 1.0], w_posture [0, 0], w_ssm 0.1, w_dsa 0,
  //                  w_pow 0, w_epd 0.1, w_vibe 0.1 (the reference of 5.3.3 and 7.2)
  //  efficiency      as path_following with w_epd 1.0 (5.3.3 and 7.2 eff_prio)
  //  stability       as path_following with w_ssm 1.0 (5.3.3)
  //  vibration       as path_following with w_vibe 1.0 (7.2 vib_prio)
  //  accuracy        as path_following with w_ssm, w_epd, w_vibe 0 (7.2 acc_prio)
  //  scores          as path_following with w_dsa 1.0 and w_epd 1.0: EBBA's, ranking by the
  //                  features behind the run's scores (5.3.1: accuracy, efficiency, stability)
  // InputError listing the presets for another name.
  static Prioritization preset(const std::string& name);
  static const std::vector<std::string>& presetNames();

  // A YAML map `feature: weight` over the performance feature names, optionally
  //   base: PRESET            weights not listed are the preset's (otherwise 0)
  //   context: {slope_x: 1, ...}   w_z (features not listed: 1)
  // Unknown names, non-numbers, negative or non-finite weights and an all-zero w or w_z are
  // InputErrors with file and line.
  static Prioritization fromYaml(const YamlNode& root);
  static Prioritization loadFile(const std::string& file);
  // A preset name, or else a YAML file (the CLI's --prio).
  static Prioritization presetOrFile(const std::string& name_or_file);

  // Throws InputError (naming `name`) unless every weight is finite and >= 0 and w and w_z each
  // have a positive weight.
  void validate() const;
};

}  // namespace ebba::adaptation
