#include "adaptation/experience_csv.h"

#include <fstream>
#include <istream>
#include <ostream>

#include "adaptation/round_trip.h"
#include "core/input_error.h"

namespace ebba::adaptation {

using control::kBehaviorSize;
using control::paramInfo;

namespace {
constexpr int kMetaColumns = 12;
constexpr int kColumns = kMetaColumns + kBehaviorSize + kContextSize + kPerformanceSize;

// RFC 4180 quoting where needed (names may hold commas or quotes, never line breaks).
std::string csvField(const std::string& s) {
  bool quote = !s.empty() && (s.front() == ' ' || s.back() == ' ');
  for (char c : s) quote = quote || c == ',' || c == '"';
  if (!quote) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Splits one line into fields; false on a malformed quote.
bool splitCsvLine(const std::string& line, std::vector<std::string>* fields, std::string* why) {
  fields->clear();
  std::string cur;
  size_t i = 0;
  while (true) {
    cur.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      while (true) {
        if (i >= line.size()) {
          *why = "unterminated quoted field";
          return false;
        }
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cur += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        cur += line[i++];
      }
      if (i < line.size() && line[i] != ',') {
        *why = "text after a closing quote";
        return false;
      }
    } else {
      while (i < line.size() && line[i] != ',') {
        if (line[i] == '"') {
          *why = "quote inside an unquoted field";
          return false;
        }
        cur += line[i++];
      }
    }
    fields->push_back(cur);
    if (i >= line.size()) return true;
    ++i;  // the comma
  }
}
}  // namespace

const std::vector<std::string>& experienceCsvHeader() {
  static const std::vector<std::string> header = [] {
    std::vector<std::string> h = {"robot",     "setup",     "action",       "motion_controller",
                                  "selection", "label",     "operator",     "session",
                                  "track",     "wall_time", "sim_time [s]", "cycle_duration [s]"};
    for (const auto& p : paramInfo()) h.push_back(labelWithUnit(p.name, p.unit));
    for (const auto& f : contextInfo()) h.push_back(labelWithUnit(f.name, f.unit));
    for (const auto& f : performanceInfo()) h.push_back(labelWithUnit(f.name, f.unit));
    return h;
  }();
  return header;
}

void writeExperienceCsv(std::ostream& out, const std::vector<Experience>& es) {
  const auto& header = experienceCsvHeader();
  for (size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << csvField(header[i]);
  out << '\n';
  for (const auto& e : es) {
    out << csvField(e.robot) << ',' << csvField(e.setup) << ',' << csvField(e.action) << ','
        << csvField(e.motion_controller) << ',' << selectionName(e.selection) << ','
        << csvField(e.label) << ',' << csvField(e.operator_name) << ',' << csvField(e.session)
        << ',' << csvField(e.track) << ',' << csvField(e.wall_time) << ',' << roundTrip(e.sim_time)
        << ',' << roundTrip(e.cycle_duration);
    for (double v : e.b.values) out << ',' << roundTrip(v);
    for (double v : e.z) out << ',' << roundTrip(v);
    for (double v : e.p) out << ',' << roundTrip(v);
    out << '\n';
  }
}

std::vector<CsvExperience> readExperienceCsv(std::istream& in, const std::string& name) {
  std::vector<CsvExperience> rows;
  std::string line, why;
  std::vector<std::string> f;
  int lineNo = 0;
  bool blank_seen = false;
  const auto& header = experienceCsvHeader();
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) {
      blank_seen = true;
      continue;
    }
    if (blank_seen) throw InputError(name, lineNo - 1, "empty line inside the data");
    if (!splitCsvLine(line, &f, &why)) throw InputError(name, lineNo, why);
    if (lineNo == 1) {
      for (size_t i = 0; i < header.size(); ++i) {
        if (i >= f.size()) {
          throw InputError(name, 1, "header: missing column '" + header[i] + "'");
        }
        if (f[i] != header[i]) {
          throw InputError(name, 1,
                           "header: column " + std::to_string(i + 1) + " is '" + f[i] +
                               "', expected '" + header[i] + "'");
        }
      }
      if (f.size() > header.size()) {
        throw InputError(name, 1, "header: unexpected column '" + f[header.size()] + "'");
      }
      continue;
    }
    if (static_cast<int>(f.size()) != kColumns) {
      throw InputError(
          name, lineNo,
          "expected " + std::to_string(kColumns) + " fields, found " + std::to_string(f.size()));
    }
    CsvExperience row;
    row.line = lineNo;
    Experience& e = row.experience;
    e.robot = f[0];
    e.setup = f[1];
    e.action = f[2];
    e.motion_controller = f[3];
    if (!parseSelection(f[4], &e.selection)) {
      throw InputError(name, lineNo, "selection must be 'manual' or 'auto', not '" + f[4] + "'");
    }
    e.label = f[5];
    e.operator_name = f[6];
    e.session = f[7];
    e.track = f[8];
    e.wall_time = f[9];
    auto number = [&](int col, double* out, bool allow_nan) {
      if (!parseRoundTrip(f[col], out, allow_nan)) {
        throw InputError(name, lineNo,
                         "column '" + header[col] + "': '" + f[col] + "' is not a " +
                             (allow_nan ? "number or nan" : "finite number"));
      }
    };
    number(10, &e.sim_time, false);
    number(11, &e.cycle_duration, false);
    int c = kMetaColumns;
    for (int i = 0; i < kBehaviorSize; ++i) number(c++, &e.b[i], false);
    for (int i = 0; i < kContextSize; ++i) number(c++, &e.z[i], true);
    for (int i = 0; i < kPerformanceSize; ++i) number(c++, &e.p[i], true);
    rows.push_back(row);
  }
  if (lineNo == 0) throw InputError(name, 0, "empty file (no header)");
  return rows;
}

std::int64_t exportExperienceCsv(const BehaviorLibrary& library, const ExperienceFilter& f,
                                 const std::string& path) {
  const auto es = library.experiences(f);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "cannot write the CSV file");
  writeExperienceCsv(out, es);
  out.close();
  if (!out) throw InputError(path, 0, "writing the CSV file failed");
  return static_cast<std::int64_t>(es.size());
}

std::int64_t importExperienceCsv(BehaviorLibrary& library, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot read the CSV file");
  const auto rows = readExperienceCsv(in, path);
  std::vector<Experience> es;
  es.reserve(rows.size());
  for (const auto& r : rows) {
    try {
      library.validate(r.experience);
    } catch (const InputError& err) {
      throw InputError(path, r.line, err.reason());
    }
    es.push_back(r.experience);
  }
  library.storeAll(es);
  return static_cast<std::int64_t>(es.size());
}

}  // namespace ebba::adaptation
