// Determinism while walking: the same seed gives the same state hash after a walk over the drc
// track (in one process, and the same report through the CLI); another seed another one (the
// sensor noise feeds the controller's reflexes, so the trajectory differs).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "app/station/scenario.h"
#include "app/station/station.h"
#include "sim/simulation.h"

using namespace ebba;
using namespace ebba::app;

namespace {

std::uint64_t walkHash(std::uint64_t seed, double seconds) {
  StationOptions opt;
  opt.sim.seed = seed;
  Station st(loadScenario("hexapod", "drc"), opt);
  st.controller().setBehaviorImmediately(st.controller().schema().defaults());
  st.setFollowPath(true);
  const long long steps = static_cast<long long>(seconds / 0.001);
  for (long long i = 0; i < steps; ++i) EXPECT_TRUE(st.step());
  return st.simulation().stateHash();
}

TEST(DeterminismWalk, SameSeedSameHashAfterAWalkOverDrc) {
  const std::uint64_t a = walkHash(11, 6.0), b = walkHash(11, 6.0), c = walkHash(12, 6.0);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

nlohmann::json cliWalk(int seed) {
  const std::string cmd = std::string(EBBA_CLI) +
                          " walk --robot hexapod --track drc --follow-path --duration 5 --seed " +
                          std::to_string(seed) + " 2>/dev/null";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {};
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  EXPECT_EQ(pclose(p), 0) << out;
  nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << out;
  j.erase("wall_time_s");  // the only fields that depend on the machine
  j.erase("real_time_factor");
  j.erase("seed");
  return j;
}

TEST(DeterminismWalk, SameSeedSameReportThroughTheCli) {
  const nlohmann::json a = cliWalk(3), b = cliWalk(3), c = cliWalk(4);
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_NE(a.dump(), c.dump());
}

}  // namespace
