// Numeric CSV loading: the Sarcos file and the errors for bad files.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "adaptation/csv_matrix.h"
#include "core/input_error.h"
#include "sarcos_fixture.h"

namespace ebba::adaptation {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string p = (std::filesystem::temp_directory_path() /
                         ("ebba_csv_" + std::to_string(::getpid()) + "_" + name))
                            .string();
  std::ofstream(p) << text;
  return p;
}

TEST(CsvMatrix, LoadsSarcos) {
  const Eigen::MatrixXd m = CsvMatrix::load(testing::sarcosPath(), 28);
  EXPECT_EQ(m.rows(), 4449);
  EXPECT_EQ(m.cols(), 28);
  EXPECT_TRUE(m.allFinite());
}

TEST(CsvMatrix, ParsesNumbersSpacesAndCrlf) {
  const std::string p = writeTemp("ok.csv", "1, 2.5,-3e2\r\n4,5,6\n\n");
  const Eigen::MatrixXd m = CsvMatrix::load(p);
  ASSERT_EQ(m.rows(), 2);
  ASSERT_EQ(m.cols(), 3);
  EXPECT_EQ(m(0, 2), -300.0);
  EXPECT_EQ(m(1, 0), 4.0);
  std::remove(p.c_str());
}

void expectError(const std::string& path, int line, const std::string& part, int cols = -1) {
  try {
    CsvMatrix::load(path, cols);
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), line);
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(CsvMatrix, BadFilesNameFileAndLine) {
  expectError("/nonexistent/data.csv", 0, "cannot open");
  const std::string a = writeTemp("nan.csv", "1,2,3\n4,abc,6\n");
  expectError(a, 2, "'abc' is not a number");
  const std::string b = writeTemp("cols.csv", "1,2,3\n4,5,6\n7,8\n");
  expectError(b, 3, "expected 3 columns, found 2");
  expectError(b, 1, "expected 4 columns", 4);
  const std::string c = writeTemp("empty.csv", "\n\n");
  expectError(c, 0, "no data rows");
  const std::string d = writeTemp("trailing.csv", "1,2,\n");
  expectError(d, 1, "column 3");
  for (const auto& p : {a, b, c, d}) std::remove(p.c_str());
}

}  // namespace
}  // namespace ebba::adaptation
