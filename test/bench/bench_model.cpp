// Speed of the model-based configurator (thesis 6.1, Table 7.2: t_solve 0.85 s on Charlie; the
// issue asks for at most 50 ms median): one solve of eq. 6.5 with CMA-ES and PSO on synthetic
// performance functions (3 adaptable parameters as in test_model_configurator, and the 8 of
// Table 7.1), and one model prediction, with a full SOGPR kernel (M = 200). Report the median
// rows (repetitions); the counters give evaluations per solve and the converged fraction.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>

#include "adaptation/model_based_configurator.h"
#include "adaptation/performance_model.h"

namespace {

using namespace ebba::adaptation;
using ebba::control::Param;
constexpr int kVx = static_cast<int>(PerformanceFeature::velocity_x);
constexpr int kVrot = static_cast<int>(PerformanceFeature::velocity_rot);
constexpr int kPower = static_cast<int>(PerformanceFeature::power);

LibraryConfig config(bool table71) {
  LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("quadruped"));
  c.adaptable.fill(false);
  if (table71) {  // Table 7.1's eight parameters (the shipped library adds two more)
    for (Param p :
         {Param::step_length_z, Param::turn_rate, Param::t_cycle, Param::phase_shift,
          Param::step_base_x, Param::body_shift_x, Param::body_shift_z, Param::com_cpg_scale})
      c.adaptable[static_cast<int>(p)] = true;
    return c;
  }
  for (Param p : {Param::step_length_x, Param::t_cycle, Param::step_length_z})
    c.adaptable[static_cast<int>(p)] = true;
  return c;
}

// Synthetic p(b, z): smooth, with an interior optimum for the benchmark's query.
Performance truth(const LibraryConfig& c, const ebba::control::Behavior& b, const Context& z) {
  Performance p{};
  auto u = [&](Param q) {
    const int i = static_cast<int>(q);
    return c.behavior.normalize(i, b[i]);
  };
  if (!c.adaptable[static_cast<int>(Param::step_length_x)]) {  // Table 7.1
    p[kVx] = 0.2 * (1.0 - u(Param::t_cycle)) * (0.4 + 0.6 * u(Param::phase_shift)) +
             0.02 * u(Param::step_base_x);
    p[kVrot] = 8.0 * (2.0 * u(Param::turn_rate) - 1.0);
    p[kPower] = 40.0 + 300.0 * std::pow(u(Param::t_cycle) - 0.3, 2) +
                100.0 * std::pow(u(Param::step_length_z) - 0.5, 2) +
                50.0 * u(Param::com_cpg_scale) + 30.0 * std::pow(u(Param::body_shift_z) - 0.5, 2) +
                20.0 * std::pow(u(Param::body_shift_x) - 0.5, 2);
  } else {
    const double slx = b[Param::step_length_x], tc = b[Param::t_cycle];
    const double slz = b[Param::step_length_z];
    p[kVx] = 2.0 * slx / tc;
    p[kPower] = 40.0 + 320.0 / tc + 1000.0 * slx * slx + 3000.0 * (slz - 0.12) * (slz - 0.12);
  }
  p[kPower] += 2.0 * std::fabs(z[0]);
  p[3] = 0.42;
  p[4] = 0.4;
  p[5] = 0.1;
  p[6] = 30.0;
  p[8] = 1.0;
  p[9] = 1.0;
  return p;
}

PerformanceModel train(bool table71) {
  const LibraryConfig c = config(table71);
  PerformanceModelOptions o;
  o.sogpr.delta_min = 0.1;
  PerformanceModel m(c, o);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Experience> es;
  for (int n = 0; n < 1500; ++n) {
    Experience e;
    e.robot = c.robot;
    e.b = c.behavior.defaults();
    for (int i : m.adaptable()) e.b[i] = m.denormalizeParam(i, u01(rng));
    e.z = {-10.0 + 20.0 * u01(rng), 0.0, 0.0, 0.0};
    e.p = truth(c, e.b, e.z);
    for (int f = 0; f < kPerformanceSize; ++f)
      e.p[f] += 0.01 * (c.performance_limits[f].max - c.performance_limits[f].min) * noise(rng);
    es.push_back(e);
  }
  m.train(es);
  return m;
}

const PerformanceModel& model(bool table71) {
  static const PerformanceModel m3 = train(false);
  static const PerformanceModel m8 = train(true);
  return table71 ? m8 : m3;
}

void solve(benchmark::State& st, bool table71, ConfiguratorOptimizer opt, bool uncertainty) {
  const PerformanceModel& m = model(table71);
  ConfiguratorOptions o;
  o.optimizer = opt;
  o.use_uncertainty = uncertainty;
  Performance a;
  a.fill(std::numeric_limits<double>::quiet_NaN());
  a[kVx] = 0.1;
  if (table71) a[kVrot] = 0.0;
  std::array<double, kPerformanceSize> w{};
  w[kVx] = 0.8;
  w[kVrot] = 1.0;
  w[kPower] = 0.1;
  long long evals = 0, converged = 0, n = 0;
  double last_cost = 0;
  for (auto _ : st) {
    o.seed = static_cast<std::uint64_t>(++n);
    const ConfiguratorResult r = ModelBasedConfigurator(m, o).solve("walk", a, {0, 0, 0, 0}, w);
    evals += r.evaluations;
    converged += r.converged ? 1 : 0;
    benchmark::DoNotOptimize(r.cost.total);
    last_cost = r.cost.total;
  }
  st.counters["evals"] = static_cast<double>(evals) / static_cast<double>(n);
  st.counters["converged"] = static_cast<double>(converged) / static_cast<double>(n);
  st.counters["kernel"] = m.sogpr().size();
  st.counters["cost"] = last_cost;
}

void BM_Solve3_Cmaes(benchmark::State& st) {
  solve(st, false, ConfiguratorOptimizer::Cmaes, true);
}
void BM_Solve3_Pso(benchmark::State& st) {
  solve(st, false, ConfiguratorOptimizer::Pso, true);
}
void BM_Solve3_CmaesNoUncertainty(benchmark::State& st) {
  solve(st, false, ConfiguratorOptimizer::Cmaes, false);
}
void BM_Solve8_Cmaes(benchmark::State& st) {
  solve(st, true, ConfiguratorOptimizer::Cmaes, true);
}
void BM_Solve8_Pso(benchmark::State& st) {
  solve(st, true, ConfiguratorOptimizer::Pso, true);
}

#define EBBA_SOLVE_BENCH(fn)          \
  BENCHMARK(fn)                       \
      ->Unit(benchmark::kMillisecond) \
      ->Iterations(10)                \
      ->Repetitions(9)                \
      ->ReportAggregatesOnly(true)
EBBA_SOLVE_BENCH(BM_Solve3_Cmaes);
EBBA_SOLVE_BENCH(BM_Solve3_Pso);
EBBA_SOLVE_BENCH(BM_Solve3_CmaesNoUncertainty);
EBBA_SOLVE_BENCH(BM_Solve8_Cmaes);
EBBA_SOLVE_BENCH(BM_Solve8_Pso);

void BM_ModelPredict(benchmark::State& st) {
  const PerformanceModel& m = model(st.range(0) != 0);
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(m.inputDim(), 0.4);
  Eigen::VectorXd mean(kPerformanceSize);
  double var = 0;
  for (auto _ : st) {
    m.predictNormalized(x, mean, &var);
    benchmark::DoNotOptimize(mean.data());
    benchmark::DoNotOptimize(var);
  }
}
BENCHMARK(BM_ModelPredict)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ModelPredictPhysical(benchmark::State& st) {
  const PerformanceModel& m = model(true);
  const ebba::control::Behavior b = m.config().behavior.defaults();
  for (auto _ : st) benchmark::DoNotOptimize(m.predict(b, {0, 0, 0, 0}).mean[0]);
}
BENCHMARK(BM_ModelPredictPhysical)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
