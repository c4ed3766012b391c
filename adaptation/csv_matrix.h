// CsvMatrix: loads a purely numeric, comma-separated file without header (such as the Sarcos
// data) into an Eigen matrix; bad files raise ebba::InputError naming the file and line.
#pragma once

#include <string>

#include <Eigen/Dense>

namespace ebba::adaptation {

class CsvMatrix {
 public:
  // One row per non-empty line. expected_columns < 0: the first line sets the column count.
  static Eigen::MatrixXd load(const std::string& path, int expected_columns = -1);
};

}  // namespace ebba::adaptation
