#include "adaptation/experience_csv.h"

#include <fstream>
#include <istream>
#include <iterator>
#include <ostream>
#include <sstream>

#include "adaptation/round_trip.h"
#include "core/checksum.h"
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

const char* const kChecksumLine = "# EBBA experiences; crc64 of the lines below: ";

std::vector<CsvExperience> readExperienceCsv(std::istream& stream, const std::string& name) {
  std::string text((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  // An exported file's first line holds the CRC-64 of the rest (exportExperienceCsv): a file
  // damaged or cut short after export is refused. Files without that line (written by hand or
  // by a spreadsheet) are read as they are.
  int first = 1;  // file line of the CSV header
  const std::string key = kChecksumLine;
  if (text.compare(0, key.size(), key) == 0) {
    const size_t eol = text.find('\n');
    std::string hex =
        text.substr(key.size(), eol == std::string::npos ? std::string::npos : eol - key.size());
    if (!hex.empty() && hex.back() == '\r') hex.pop_back();
    const auto stored = parseCrc64Hex(hex);
    if (!stored) throw InputError(name, 1, "malformed checksum '" + hex + "'");
    const std::string_view body =
        eol == std::string::npos ? std::string_view() : std::string_view(text).substr(eol + 1);
    if (*stored != crc64(body)) {
      throw InputError(name, 1,
                       "checksum mismatch: the file was changed or cut short after export (to "
                       "import a file you edited on purpose, delete this first line)");
    }
    text = std::string(body);
    first = 2;
  }
  std::istringstream in(text);
  std::vector<CsvExperience> rows;
  std::string line, why;
  std::vector<std::string> f;
  int lineNo = first - 1;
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
    if (lineNo == first) {
      for (size_t i = 0; i < header.size(); ++i) {
        if (i >= f.size()) {
          throw InputError(name, first, "header: missing column '" + header[i] + "'");
        }
        if (f[i] != header[i]) {
          throw InputError(name, first,
                           "header: column " + std::to_string(i + 1) + " is '" + f[i] +
                               "', expected '" + header[i] + "'");
        }
      }
      if (f.size() > header.size()) {
        throw InputError(name, first, "header: unexpected column '" + f[header.size()] + "'");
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
  if (lineNo < first) throw InputError(name, 0, "empty file (no header)");
  return rows;
}

std::int64_t exportExperienceCsv(const BehaviorLibrary& library, const ExperienceFilter& f,
                                 const std::string& path) {
  const auto es = library.experiences(f);
  std::ostringstream body;
  writeExperienceCsv(body, es);
  const std::string text = body.str();
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "cannot write the CSV file");
  out << kChecksumLine << crc64Hex(crc64(text)) << '\n' << text;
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
      library.validateImported(r.experience);
    } catch (const InputError& err) {
      throw InputError(path, r.line, err.reason());
    }
    es.push_back(r.experience);
  }
  return library.storeNew(es);
}

}  // namespace ebba::adaptation
