// CSV export and import of experiences for pandas and spreadsheets (DESIGN "Data"): one row per
// experience, a header of feature names with units ("t_cycle [s]"), every metadata column, and
// numbers in shortest round-trip form, so export -> import -> export is byte-identical.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "adaptation/experience.h"
#include "adaptation/knowledge_base.h"

namespace ebba::adaptation {

// The header columns in order: robot, setup, action, motion_controller, selection, label,
// operator, session, track, wall_time, "sim_time [s]", "cycle_duration [s]", the 19 behavior
// parameters, the 4 context features and the 10 performance features (each "name [unit]").
const std::vector<std::string>& experienceCsvHeader();

void writeExperienceCsv(std::ostream& out, const std::vector<Experience>& es);

struct CsvExperience {
  Experience experience;
  int line = 0;  // 1-based line in the file (the header is line 1)
};
// Parses a whole CSV document; any malformed row is an InputError naming `name` and its line.
std::vector<CsvExperience> readExperienceCsv(std::istream& in, const std::string& name);

// Writes the experiences matching `f` to a file; returns how many.
std::int64_t exportExperienceCsv(const BehaviorLibrary& library, const ExperienceFilter& f,
                                 const std::string& path);
// Imports a CSV file all-or-nothing: every row is parsed and validated against the library
// (robot, declared setups, behavior limits, ...) before one transaction stores them; the first
// bad row is an InputError with the file and line, and then nothing is imported. Rows already
// in the library (experienceIdentity) are skipped, so importing twice adds nothing the second
// time. Returns the number of rows added.
std::int64_t importExperienceCsv(BehaviorLibrary& library, const std::string& path);

}  // namespace ebba::adaptation
