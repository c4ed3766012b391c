// Replays the fuzz corpus (test/fuzz/corpus/TARGET/*: crashers found and fixed, and inputs that
// reached new code) through the same entry points the fuzzer uses, on every ./ebba.sh test and
// with any compiler: every input must be accepted or refused with an InputError.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "test/fuzz/fuzz_targets.h"

namespace fs = std::filesystem;

namespace {

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class FuzzCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzCorpus, EveryInputIsAcceptedOrAnInputError) {
  const ebba::fuzz::TargetInfo* t = ebba::fuzz::findTarget(GetParam());
  ASSERT_NE(t, nullptr);
  const fs::path dir = fs::path(EBBA_FUZZ_CORPUS_DIR) / GetParam();
  ASSERT_TRUE(fs::is_directory(dir)) << dir << " is missing (the shipped seeds at least)";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string bytes = readAll(entry.path());
    ++n;
    try {
      ebba::fuzz::runOne(*t, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << entry.path() << ": not an InputError: " << e.what();
    } catch (...) {
      ADD_FAILURE() << entry.path() << ": an exception that is not a std::exception";
    }
  }
  EXPECT_GT(n, 0) << dir;
}

std::vector<std::string> targetNames() {
  std::vector<std::string> v;
  for (const auto& t : ebba::fuzz::targets()) v.push_back(t.name);
  return v;
}

INSTANTIATE_TEST_SUITE_P(Replay, FuzzCorpus, ::testing::ValuesIn(targetNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
