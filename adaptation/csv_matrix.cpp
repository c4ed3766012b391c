#include "adaptation/csv_matrix.h"

#include <cmath>
#include <fstream>
#include <vector>

#include "core/input_error.h"
#include "core/number_text.h"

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
    size_t start = 0;
    while (true) {
      const size_t comma = line.find(',', start);
      const size_t stop = comma == std::string::npos ? line.size() : comma;
      std::string cell = line.substr(start, stop - start);
      const size_t b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t");
      cell = b == std::string::npos ? std::string() : cell.substr(b, e - b + 1);
      // Locale-independent (strtod would read "0.5" as 0 under LANG=de_DE in the station).
      const auto v = parseDouble(cell);
      if (!v || !std::isfinite(*v)) {
        throw InputError(
            path, line_no,
            "column " + std::to_string(count + 1) + ": '" + cell + "' is not a number");
      }
      values.push_back(*v);
      ++count;
      if (comma == std::string::npos) break;
      start = comma + 1;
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
