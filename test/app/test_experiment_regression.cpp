// `ebba experiment run regression` at a toy size: a smooth CSV function and a recorded library,
// every method on the same folds, the report's formats, and bad data named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "adaptation/split_mix64.h"
#include "cli_run.h"
#include "experiment_test_util.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace ebba::app {
namespace {

using experiment_test::lines;
using experiment_test::readJson;
using experiment_test::readText;

// 160 rows of two smooth outputs of three inputs, with a little noise.
std::string writeSmoothCsv(const fs::path& dir) {
  const std::string path = (dir / "smooth.csv").string();
  std::ofstream f(path);
  adaptation::SplitMix64 rng(4);
  for (int i = 0; i < 160; ++i) {
    const double a = rng.uniform(), b = rng.uniform(), c = rng.uniform();
    f << a << "," << b << "," << c << "," << std::sin(3 * a) + b + 0.01 * rng.normal() << ","
      << std::cos(2 * c) * a + 0.01 * rng.normal() << "\n";
  }
  return path;
}

TEST(ExperimentCli, RegressionComparesEveryMethodOnTheSameFolds) {
  const fs::path dir = experiment_test::scratch("regression");
  const std::string csv = writeSmoothCsv(dir);
  const std::string lib = experiment_test::recordLibrary(dir);
  const fs::path out = dir / "out";
  const CliResult r = runCli("experiment run regression --data " + csv + ":3 --library " + lib +
                                 " --seeds 2 --jobs 2 --out " + out.string(),
                             false);
  ASSERT_EQ(r.status, 0) << r.out;
  const json j = readJson(out / "regression.json");
  EXPECT_EQ(j.at("experiment"), "regression");
  EXPECT_EQ(j.at("folds"), 2);
  ASSERT_EQ(j.at("runs").size(), 4u);  // 2 data sets x 2 folds
  const size_t methods = j.at("methods").size();
  // 8 SOGPR option sets with the thesis' posterior, 4 with the sparse one (importance-based
  // replacement only), exact, subset, 2 I-SSGPR.
  EXPECT_EQ(methods, 16u);
  EXPECT_EQ(j.at("methods").at("sogpr-M200-dd0.3-a0.9-ib-ft-sparse").at("posterior"), "sparse")
      << j.at("methods").dump();
  std::set<std::string> datasets;
  for (const json& run : j.at("runs")) {
    datasets.insert(run.at("dataset").get<std::string>());
    const json& res = run.at("result");
    ASSERT_FALSE(res.contains("error")) << res.dump();
    const json& m = res.at("methods");
    ASSERT_EQ(m.size(), methods);
    const int nTrain = m.at("exact").at("n_train").get<int>();
    for (const auto& [name, v] : m.items()) {
      EXPECT_EQ(v.at("n_test").get<int>(), m.at("exact").at("n_test").get<int>()) << name;
      EXPECT_TRUE(std::isfinite(v.at("mse01").get<double>())) << name;
      if (name.rfind("subset", 0) != 0) {
        EXPECT_EQ(v.at("n_train").get<int>(), nTrain) << name;
      }
    }
    // Fewer training points than the subset's 200: the subset GP is the exact GP.
    if (nTrain < 200) {
      EXPECT_DOUBLE_EQ(m.at("subset-M200").at("mse01").get<double>(),
                       m.at("exact").at("mse01").get<double>());
    }
    if (run.at("dataset") == "smooth") {
      EXPECT_EQ(res.at("rows"), 160);
      EXPECT_LT(m.at("exact").at("nmse").get<double>(), 0.1);  // a smooth function is learned
    }
  }
  EXPECT_EQ(datasets, (std::set<std::string>{"smooth", "lib"}));
  const auto csvLines = lines(readText(out / "regression.csv"));
  EXPECT_EQ(csvLines.size(), 1 + 4 * methods);
  const std::string md = readText(out / "regression.md");
  EXPECT_NE(md.find("## smooth (CSV, 160 samples)"), std::string::npos) << md;
  EXPECT_NE(md.find("## lib (knowledge base"), std::string::npos) << md;
  EXPECT_NE(md.find(j.at("finding_holds").get<bool>() ? "holds**" : "does not hold**"),
            std::string::npos)
      << md;
  EXPECT_EQ(readText(out / "regression.png").substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));

  // Run again: every fold is found stored, the report is the same.
  const CliResult again = runCli("experiment run regression --data " + csv + ":3 --library " + lib +
                                     " --seeds 2 --out " + out.string(),
                                 false);
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("4 found done"), std::string::npos) << again.out;
  EXPECT_EQ(readJson(out / "regression.json").at("runs").dump(), j.at("runs").dump());
  fs::remove_all(dir);
}

TEST(ExperimentCli, RegressionNamesBadData) {
  const fs::path dir = experiment_test::scratch("regression_bad");
  const std::string csv = writeSmoothCsv(dir);
  const std::string out = " --out " + (dir / "out").string();
  CliResult r = runCli("experiment run regression" + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("name the data"), std::string::npos) << r.out;
  r = runCli("experiment run regression --data " + csv + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("give FILE.csv:N"), std::string::npos) << r.out;
  r = runCli("experiment run regression --data " + (dir / "none.csv").string() + ":3" + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("none.csv"), std::string::npos) << r.out;
  r = runCli("experiment run regression --data " + csv + ":5" + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("leave no output"), std::string::npos) << r.out;
  std::ofstream(dir / "bad.csv") << "1,2,3\n4,x,6\n";
  r = runCli("experiment run regression --data " + (dir / "bad.csv").string() + ":2" + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("bad.csv:2"), std::string::npos) << r.out;
  r = runCli("experiment run regression --library " + (dir / "none.ebba").string() + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("none.ebba"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ebba::app
