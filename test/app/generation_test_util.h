// What the generation tests share: a scratch folder of the test process, files in it, and a
// library's content per pair, to compare two libraries (a sharded, merged or Slurm run against
// a local one) experience by experience.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "adaptation/knowledge_base.h"

namespace ebba::test {

// A folder of this test process: fixed names inside never meet those of a test run of another
// checkout on the same machine (two runs deleting each other's libraries).
inline std::filesystem::path processTmpDir(const std::string& prefix) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

inline std::string readText(const std::string& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Per pair (session): its experiences as text (time, cycle, track, label, behavior, context,
// performance at full precision), sorted: two libraries hold the same knowledge when these
// maps are equal, whatever the row ids and the order of storing.
inline std::map<std::string, std::vector<std::string>> contentOf(const std::string& library) {
  std::map<std::string, std::vector<std::string>> pairs;
  const auto lib = adaptation::BehaviorLibrary::open(library);
  adaptation::ExperienceFilter f;
  f.all_setups = true;
  for (const auto& e : lib.experiences(f)) {
    std::ostringstream s;
    s.precision(17);
    s << e.sim_time << "|" << e.cycle_duration << "|" << e.track << "|" << e.label << "|"
      << e.operator_name;
    for (double v : e.b.values) s << "," << v;
    for (double v : e.z) s << ";" << v;
    for (double v : e.p) s << ":" << v;
    pairs[e.session].push_back(s.str());
  }
  for (auto& [k, v] : pairs) std::sort(v.begin(), v.end());
  return pairs;
}

}  // namespace ebba::test
