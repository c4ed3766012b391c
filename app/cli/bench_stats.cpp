#include "app/cli/bench_stats.h"

#include "sim/simulation.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ebba::app {

Spread spreadOf(std::vector<double> v) {
  Spread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  s.median = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  s.min = v.front();
  s.max = v.back();
  return s;
}

nlohmann::json spreadJson(const Spread& s) {
  return {{"median", s.median}, {"min", s.min}, {"max", s.max}, {"n", s.n}};
}

std::string spreadText(const Spread& s, int precision) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.*f [%.*f, %.*f]", precision, s.median, precision, s.min,
                precision, s.max);
  return buf;
}

AbResult interleaved(int reps, const std::function<double()>& a, const std::function<double()>& b) {
  AbResult r;
  for (int i = 0; i < reps; ++i) {
    double va = 0.0, vb = 0.0;
    if (i % 2 == 0) {
      va = a();
      vb = b();
    } else {
      vb = b();
      va = a();
    }
    r.a.push_back(va);
    r.b.push_back(vb);
    r.ratio.push_back(vb != 0.0 ? va / vb : 0.0);
  }
  return r;
}

double threadCpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double standingUsPerStep(const Scenario& scenario, const sim::PhysicsParams& physics,
                         double seconds, bool bare) {
  sim::SimulationOptions opt;
  opt.physics = physics;
  sim::Simulation s(scenario.robot, scenario.track, opt);
  s.run(0.5);  // settle on the ground first
  const long long steps = std::max(1LL, std::llround(seconds / physics.step_s));
  const double c0 = threadCpuSeconds();
  for (long long i = 0; i < steps; ++i) {
    if (bare) {
      s.robot().applyServos();
      s.world().stepBare();
      s.robot().carryWarmStart();  // the warm start is physics, not bookkeeping
    } else {
      s.step();
    }
  }
  return (threadCpuSeconds() - c0) * 1e6 / static_cast<double>(steps);
}

}  // namespace ebba::app
