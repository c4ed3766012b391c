// Versioned SOGPR file: round trip, wrong version, truncation, missing file.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "adaptation/sogpr.h"
#include "core/checksum.h"
#include "core/input_error.h"
#include "sarcos_fixture.h"

namespace ebba::adaptation {
namespace {

namespace fs = std::filesystem;

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("ebba_sogpr_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

Sogpr trainedModel(int samples, SogprPosterior posterior = SogprPosterior::Targets) {
  const Eigen::MatrixXd& d = testing::sarcosScaled();
  SogprOptions o;
  o.budget = 50;
  o.posterior = posterior;
  o.replacement = ReplacementType::Importance;
  if (posterior == SogprPosterior::Sparse) o.sparse_memory = 400;  // forgetting round-trips too
  GpHyperparameters h;
  h.signal_std = 0.4;
  h.noise_std = 0.03;
  h.lengthscales(0) = 1.4;
  Sogpr m(21, 7, o, h);
  m.setPriorMean(Eigen::VectorXd::Constant(7, 0.5));
  for (int i = 0; i < samples; ++i)
    m.learn(d.row(i).head(21).transpose(), d.row(i).tail(7).transpose());
  return m;
}

std::string readAll(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeAll(const std::string& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << s;
}

template <typename F>
std::string inputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

class SogprFileRoundTrip : public ::testing::TestWithParam<SogprPosterior> {};

TEST_P(SogprFileRoundTrip, PredictsAndLearnsIdentically) {
  Sogpr a = trainedModel(600, GetParam());
  const std::string p = tempPath("roundtrip.sogpr");
  a.save(p);
  Sogpr b = Sogpr::load(p);
  EXPECT_EQ(b.size(), a.size());
  EXPECT_EQ(b.stats().samples, a.stats().samples);
  EXPECT_EQ(b.deltaMin(), a.deltaMin());
  EXPECT_EQ(b.inputs(), a.inputs());
  EXPECT_EQ(b.outputs(), a.outputs());
  const Eigen::MatrixXd& d = testing::sarcosScaled();
  Eigen::VectorXd ma(7), va(7), mb(7), vb(7);
  for (int i = 600; i < 900; ++i) {  // keep learning: both must stay in step
    a.learn(d.row(i).head(21).transpose(), d.row(i).tail(7).transpose());
    b.learn(d.row(i).head(21).transpose(), d.row(i).tail(7).transpose());
  }
  EXPECT_EQ(b.inputs(), a.inputs());
  for (int i = 1000; i < 1050; ++i) {
    a.predict(d.row(i).head(21).transpose(), ma, va);
    b.predict(d.row(i).head(21).transpose(), mb, vb);
    EXPECT_LT((ma - mb).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(va(0), vb(0), 1e-9);
  }
  EXPECT_EQ(b.posterior(), GetParam());
  std::remove(p.c_str());
}

INSTANTIATE_TEST_SUITE_P(Posteriors, SogprFileRoundTrip,
                         ::testing::Values(SogprPosterior::Targets, SogprPosterior::Sparse),
                         [](const auto& info) {
                           return info.param == SogprPosterior::Sparse ? "Sparse" : "Targets";
                         });

// A sparse posterior whose stored sums are not those of any stream (here P with a large
// negative diagonal, the checksum made to match) is refused with the file named, not used.
TEST(SogprFile, ASparsePosteriorThatIsNotPositiveDefiniteIsRefused) {
  const Sogpr a = trainedModel(300, SogprPosterior::Sparse);
  std::string bytes = a.toBytes();
  const std::size_t n = static_cast<std::size_t>(a.size());
  // ... P (n x n) | B (n x 7) | s (n) | since 8 | 8 statistics | end marker 8 | CRC 8
  const std::size_t p_at = bytes.size() - 88 - 8 * (n * n + 7 * n + n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = -1e6;
    std::memcpy(&bytes[p_at + 8 * (i * n + i)], &v, sizeof v);
  }
  bytes.resize(bytes.size() - 8);
  const std::uint64_t crc = crc64(bytes);
  bytes.append(reinterpret_cast<const char*>(&crc), sizeof crc);
  const std::string msg = inputErrorOf([&] { Sogpr::fromBytes(bytes, "bad_sparse.sogpr"); });
  EXPECT_NE(msg.find("bad_sparse.sogpr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("positive definite"), std::string::npos) << msg;
}

// A version-2 file (before the posterior type) still loads, as the thesis' posterior: the file
// is rewritten here the way version 2 laid it out (no posterior type and refresh interval after
// the options, its own checksum).
TEST(SogprFile, Version2FileLoadsWithTheTargetsPosterior) {
  const Sogpr a = trainedModel(300);
  std::string v3 = a.toBytes();
  // magic 8 | version 4 | d, a, m, n 16 | delta_min, alpha_mem 16 | 7 int32 | tolerance 8 |
  // alpha interval 4 -> the posterior type, refresh interval (2 x int32) and memory (double)
  // follow at 84.
  const std::size_t at = 8 + 4 + 16 + 16 + 7 * 4 + 8 + 4;
  ASSERT_EQ(v3[at], 0);                                   // Targets
  ASSERT_EQ(static_cast<unsigned char>(v3[at + 5]), 1u);  // refresh interval 256
  std::string v2 = v3.substr(0, at) + v3.substr(at + 16, v3.size() - at - 16 - 8);
  v2[8] = 2;
  const std::uint64_t crc = crc64(v2);
  v2.append(reinterpret_cast<const char*>(&crc), sizeof crc);
  const Sogpr b = Sogpr::fromBytes(v2, "old.sogpr");
  EXPECT_EQ(b.posterior(), SogprPosterior::Targets);
  EXPECT_EQ(b.inputs(), a.inputs());
  EXPECT_EQ(b.outputs(), a.outputs());
  Eigen::VectorXd ma(7), va(7), mb(7), vb(7);
  const Eigen::MatrixXd& d = testing::sarcosScaled();
  a.predict(d.row(400).head(21).transpose(), ma, va);
  b.predict(d.row(400).head(21).transpose(), mb, vb);
  EXPECT_LT((ma - mb).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SogprFile, OtherVersionIsAClearError) {
  const std::string p = tempPath("version.sogpr");
  trainedModel(100).save(p);
  std::string bytes = readAll(p);
  bytes[8] = 7;  // version field follows the 8-byte magic
  writeAll(p, bytes);
  const std::string msg = inputErrorOf([&] { Sogpr::load(p); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find("version 7"), std::string::npos) << msg;
  std::remove(p.c_str());
}

TEST(SogprFile, TruncatedFileIsAClearError) {
  const std::string p = tempPath("truncated.sogpr");
  trainedModel(100).save(p);
  const std::string bytes = readAll(p);
  for (size_t len : {size_t(0), size_t(5), size_t(30), bytes.size() / 2, bytes.size() - 1}) {
    writeAll(p, bytes.substr(0, len));
    const std::string msg = inputErrorOf([&] { Sogpr::load(p); });
    EXPECT_NE(msg.find(p), std::string::npos) << msg;
    EXPECT_NE(msg.find("truncated"), std::string::npos) << "length " << len << ": " << msg;
  }
  std::remove(p.c_str());
}

TEST(SogprFile, MissingOrForeignFileIsAnInputError) {
  EXPECT_NE(inputErrorOf([] { Sogpr::load("/nonexistent/model.sogpr"); }).find("/nonexistent"),
            std::string::npos);
  const std::string p = tempPath("foreign.sogpr");
  writeAll(p, "hello, this is not a model at all");
  EXPECT_NE(inputErrorOf([&] { Sogpr::load(p); }).find("not a SOGPR"), std::string::npos);
  std::remove(p.c_str());
}

}  // namespace
}  // namespace ebba::adaptation
