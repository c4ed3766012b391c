// Interleaved A/B timing for `ebba bench`: both sides run in turn (A B, B A, A B, ...) in the
// same process, so that load from other processes on a shared machine hits both alike; each
// repetition gives one ratio, and the median and spread of the sides and the ratios are
// reported.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/station/scenario.h"
#include "sim/world.h"

namespace ebba::app {

struct Spread {
  double median = 0.0, min = 0.0, max = 0.0;
  int n = 0;
};
Spread spreadOf(std::vector<double> v);
nlohmann::json spreadJson(const Spread& s);
// "12.34 [11.90, 12.80]" with the given printf precision.
std::string spreadText(const Spread& s, int precision);

struct AbResult {
  std::vector<double> a, b, ratio;  // per repetition; ratio = a / b
  Spread aSpread() const { return spreadOf(a); }
  Spread bSpread() const { return spreadOf(b); }
  Spread ratioSpread() const { return spreadOf(ratio); }
};

// Runs `reps` repetitions of each side, alternating which side goes first; each side returns
// its measured figure (e.g. microseconds per step).
AbResult interleaved(int reps, const std::function<double()>& a, const std::function<double()>& b);

// The process' CPU time (user + system) of this thread, in seconds.
double threadCpuSeconds();

// CPU microseconds per physics step of a robot standing in `scenario` for `seconds` after 0.5 s
// of settling: the full simulation step, or with `bare` only the servos and ODE's step (the
// baseline of bench sim).
double standingUsPerStep(const Scenario& scenario, const sim::PhysicsParams& physics,
                         double seconds, bool bare = false);

}  // namespace ebba::app
