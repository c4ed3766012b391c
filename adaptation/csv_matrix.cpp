#include "adaptation/csv_matrix.h"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "core/input_error.h"

namespace ebba::adaptation {

Eigen::MatrixXd CsvMatrix::load(const std::string& path, int expected_columns) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open CSV file");
  std::vector<double> values;
  long cols = expected_columns;
  long rows = 0;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    long count = 0;
    const char* p = line.c_str();
    while (true) {
      const char* start = p;
      while (*p == ' ' || *p == '\t') ++p;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(p, &end);
      const char* q = end;
      while (*q == ' ' || *q == '\t') ++q;
      if (end == p || (*q != ',' && *q != '\0') || errno == ERANGE) {
        const char* stop = start;
        while (*stop && *stop != ',') ++stop;
        throw InputError(path, line_no,
                         "column " + std::to_string(count + 1) + ": '" + std::string(start, stop) +
                             "' is not a number");
      }
      values.push_back(v);
      ++count;
      if (*q == '\0') break;
      p = q + 1;
    }
    if (cols < 0) cols = count;
    if (count != cols)
      throw InputError(
          path, line_no,
          "expected " + std::to_string(cols) + " columns, found " + std::to_string(count));
    ++rows;
  }
  if (rows == 0) throw InputError(path, 0, "CSV file has no data rows");
  Eigen::MatrixXd m(rows, cols);
  for (long r = 0; r < rows; ++r)
    for (long c = 0; c < cols; ++c) m(r, c) = values[static_cast<size_t>(r * cols + c)];
  return m;
}

}  // namespace ebba::adaptation
