// Speed of the case-based configurator (thesis 5.1, 5.2) on a generated knowledge base of the
// size of CSA_Full (Table 4.1: 42,981 experiences of 13,141 behaviors): building the case base
// in memory (target 500 ms) and from a SQLite library file (the thesis' 21 s included loading),
// one rank + k-NN merge (target 5 ms median; thesis: 0.84 s). The baseline is a std::sort of
// 13,000 doubles in the same run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <vector>

#include "adaptation/case_based_configurator.h"
#include "adaptation/split_mix64.h"
#include "app/generation/behavior_generator.h"
#include "core/yaml_reader.h"

namespace {

using namespace ebba::adaptation;

constexpr int kSortSize = 13000;  // the baseline sort
constexpr int kExperiences = 43000;

const LibraryConfig& config() {
  static const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("hexapod"));
  return c;
}

// Contexts (slope_x deg, slope_y deg, obstacle_height m, roughness %) that a real run measured:
// `ebba kb generate --robot hexapod` of 4 behaviors over resources/generation/scenarios.yaml,
// 20 s per scene, 10 cycles per scene in scene order (blocks0.02-0.08-s1, flat, rough0.04-s1,
// rough0.04-s2, slope10, slope15, slope5, step0.05, step0.1).
constexpr int kRealCyclesPerScene = 10;
const Context kRealContexts[] = {
    // blocks0.02-0.08-s1
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.3, 0.0, 0.074, 1.4},
    {1.6, -0.1, 0.074, 6.2},
    {2.7, -0.3, 0.073, 7.4},
    {3.7, -0.5, 0.071, 7.8},
    {4.4, -0.4, 0.07, 7.8},
    {4.2, -0.3, 0.07, 8.0},
    {3.3, 0.0, 0.072, 8.8},
    {1.7, 0.1, 0.074, 8.4},
    // flat
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    // rough0.04-s1
    {0.0, -0.7, 0.0, 3.5},
    {0.1, -1.1, 0.0, 3.0},
    {0.2, -1.3, 0.0, 2.7},
    {0.3, -1.2, 0.0, 2.4},
    {0.2, -1.1, 0.0, 2.2},
    {-0.1, -1.2, 0.0, 2.5},
    {-0.4, -1.3, 0.0, 2.6},
    {-0.5, -1.2, 0.0, 2.7},
    {-0.4, -1.1, 0.0, 3.1},
    {-0.2, -1.0, 0.0, 3.4},
    // rough0.04-s2
    {-0.3, -0.6, 0.0, 3.2},
    {-0.7, -0.4, 0.0, 3.3},
    {-1.0, -0.3, 0.0, 3.2},
    {-1.0, -0.3, 0.0, 3.2},
    {-0.7, -0.2, 0.0, 3.2},
    {-0.2, 0.0, 0.0, 3.0},
    {0.4, 0.1, 0.0, 2.6},
    {0.6, 0.0, 0.0, 2.6},
    {0.5, -0.2, 0.0, 2.8},
    {0.2, -0.3, 0.0, 2.9},
    // slope10
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.1},
    {0.7, 0.0, 0.0, 2.1},
    {2.1, 0.0, 0.0, 4.2},
    {4.0, 0.0, 0.0, 5.3},
    {6.1, 0.0, 0.0, 5.3},
    {7.8, -0.1, 0.0, 4.2},
    {9.0, -0.5, 0.0, 2.7},
    {9.7, -0.6, 0.0, 1.0},
    // slope15
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.2},
    {1.0, 0.0, 0.02, 3.1},
    {3.2, 0.0, 0.0, 6.3},
    {5.9, 0.0, 0.0, 8.0},
    {7.9, -0.1, 0.0, 8.4},
    {9.2, -0.1, 0.0, 8.1},
    {10.5, 0.0, 0.0, 7.4},
    {11.8, 0.0, 0.0, 6.4},
    // slope5
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.1},
    {0.3, 0.0, 0.0, 1.0},
    {1.1, 0.0, 0.0, 2.1},
    {2.0, 0.0, 0.0, 2.7},
    {3.1, 0.0, 0.0, 2.6},
    {4.0, 0.0, 0.0, 2.0},
    {4.7, 0.0, 0.0, 0.9},
    {5.0, 0.0, 0.0, 0.1},
    // step0.05
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.5, 0.0, 0.048, 1.9},
    {2.5, 0.0, 0.048, 6.8},
    {4.1, 0.0, 0.046, 6.9},
    {4.8, 0.0, 0.043, 6.3},
    {4.7, 0.0, 0.043, 6.3},
    {4.0, 0.0, 0.046, 6.9},
    {2.2, 0.0, 0.048, 6.7},
    {0.1, 0.0, 0.049, 0.6},
    // step0.1
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0},
    {0.8, 0.1, 0.097, 3.6},
    {3.0, 0.1, 0.097, 12.1},
    {3.0, 0.1, 0.097, 12.1},
    {3.0, 0.1, 0.097, 12.0},
    {3.0, 0.1, 0.097, 12.0},
    {3.0, 0.1, 0.098, 12.0},
    {3.0, 0.1, 0.097, 12.1},
    {3.1, 0.1, 0.097, 12.2},
};

std::size_t realSceneCount() {
  return sizeof(kRealContexts) / sizeof(kRealContexts[0]) / kRealCyclesPerScene;
}

// A cycle of scene `scene`: one of its measured contexts with the jitter of another run on top.
Context realContext(int scene, SplitMix64& rng) {
  const int cycle = static_cast<int>(rng.below(kRealCyclesPerScene));
  Context z = kRealContexts[scene * kRealCyclesPerScene + cycle];
  if (z == Context{}) return z;  // flat ground reads exactly flat
  z[0] += 0.3 * rng.normal();
  z[1] += 0.2 * rng.normal();
  z[2] = std::max(0.0, z[2] + (z[2] > 0.0 ? 0.003 * rng.normal() : 0.0));
  z[3] = std::max(0.0, z[3] + 0.5 * rng.normal());
  return z;
}

// The knowledge base as `ebba kb generate` builds it: 12,800 behaviors of a hexapod grid (7
// parameters, 10 % noise: app/generation's BehaviorGenerator), each evaluated 3 or 4 times in
// one to three of the shipped generation scenes; the context of each cycle is one that a real
// run measured in that scene (kRealContexts) with the sensor-level jitter of a run on top, so
// that the contexts spread over the bins as real ones do (a slope scene gives flat cycles
// before the slope, a partial slope while climbing onto it, ...). Performance is a smooth
// function of the behavior plus noise.
const std::vector<Experience>& experiences() {
  static const std::vector<Experience> es = [] {
    SplitMix64 rng(42);
    const auto grid = ebba::app::BehaviorGenerator::fromYaml(
        ebba::YamlNode::loadString("parameters:\n"
                                   "  t_cycle: {range: [1.5, 3.5], values: 5}\n"
                                   "  step_length_z: {range: [0.05, 0.12], values: 4}\n"
                                   "  body_shift_z: {range: [0.18, 0.26], values: 4}\n"
                                   "  step_base_y: {range: [0.7, 0.95], values: 4}\n"
                                   "  step_base_x: {range: [0.6, 0.8], values: 4}\n"
                                   "  t_shift: {range: [0.1, 0.5], values: 5}\n"
                                   "  phase_shift: {values: [0.0, 1.0]}\n"
                                   "noise: 0.1\nbase: default\nvelocity: [0.08, 0, 0]\n"
                                   "evaluation_s: 20\n",
                                   "bench_grid.yaml"),
        config().behavior);
    const std::vector<ebba::control::Behavior> behaviors = grid.behaviors(7);
    std::vector<Experience> out;
    out.reserve(kExperiences);
    const int scenes = static_cast<int>(realSceneCount());
    for (size_t i = 0; i < behaviors.size() && static_cast<int>(out.size()) < kExperiences; ++i) {
      const ebba::control::Behavior& b = behaviors[i];
      const int evals = 3 + (i % 10 < 4 ? 1 : 0);
      const int base = static_cast<int>(rng.below(static_cast<std::uint64_t>(scenes)));
      for (int k = 0; k < evals && static_cast<int>(out.size()) < kExperiences; ++k) {
        Experience e;
        e.b = b;
        e.z = realContext((base + static_cast<int>(rng.below(3))) % scenes, rng);
        const double v = 2.0 * b[9] / b[14] + 0.02 * rng.normal();
        e.p = {v,
               0.05 * b[10] / 0.15 + 0.01 * rng.normal(),
               20.0 * b[18] + rng.normal(),
               b[5] + 0.005 * rng.normal(),
               0.8 + 0.2 * (b[13] - 0.8) + 0.01 * rng.normal(),
               0.05 + 0.2 * b[7] + 0.01 * rng.normal(),
               10.0 + 30.0 * b[7] + rng.normal(),
               100.0 + 200.0 * b[11] + 10.0 * rng.normal(),
               0.5 + 0.2 * b[11] / (0.05 + std::abs(v)) + 0.1 * rng.normal(),
               1.0 + 5.0 * b[8] + 0.5 * rng.normal()};
        e.setup = "sim";
        e.action = "walk";
        e.motion_controller = "cpg";
        e.selection = Selection::Auto;
        e.label = "bench";
        e.operator_name = "generator";
        e.session = "gen:bench:" + std::to_string(i);
        e.track = "scene";
        e.wall_time = "2024-05-01T12:00:00.000Z";
        e.cycle_duration = b[14];
        out.push_back(e);
      }
    }
    while (static_cast<int>(out.size()) < kExperiences) {  // top up with re-evaluations
      Experience e = out[out.size() % behaviors.size()];
      e.z = realContext(static_cast<int>(out.size()) % scenes, rng);
      out.push_back(e);
    }
    return out;
  }();
  return es;
}

const CaseBase& caseBase() {
  static const CaseBase cb = CaseBase::build(config(), experiences());
  return cb;
}

// Path following (Table 5.2) with a few commands and terrains, cycled through.
std::vector<CaseQuery> queries() {
  std::vector<CaseQuery> qs;
  const Prioritization prio = Prioritization::preset("path_following");
  for (int i = 0; i < 8; ++i) {
    Performance commanded;
    commanded.fill(std::numeric_limits<double>::quiet_NaN());
    commanded[0] = 0.02 * i;
    commanded[1] = 0.0;
    commanded[2] = -5.0 + 1.25 * i;
    CaseQuery q;
    q.a = config().targetValues("walk", commanded);
    q.z = {-20.0 + 5.0 * i, 2.0 * i, 0.03 * i, 10.0 * i};
    q.w = prio.w;
    q.w_z = prio.w_z;
    qs.push_back(q);
  }
  return qs;
}

void BM_Baseline_Sort13000(benchmark::State& st) {
  SplitMix64 rng(1);
  std::vector<double> src(kSortSize);
  for (auto& v : src) v = rng.uniform();
  std::vector<double> v;
  for (auto _ : st) {
    v = src;
    std::sort(v.begin(), v.end());
    benchmark::DoNotOptimize(v.data());
  }
}
BENCHMARK(BM_Baseline_Sort13000)->Unit(benchmark::kMicrosecond);

void BM_CaseBaseBuild43k(benchmark::State& st) {
  const auto& es = experiences();
  for (auto _ : st) {
    CaseBase cb = CaseBase::build(config(), es);
    benchmark::DoNotOptimize(cb.caseCount());
  }
  st.counters["cases"] = static_cast<double>(caseBase().caseCount());
  st.counters["context_evals"] = static_cast<double>(caseBase().contextEvaluationCount());
}
BENCHMARK(BM_CaseBaseBuild43k)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_RankAllAndMergeK3(benchmark::State& st) {
  const CaseBase& cb = caseBase();
  const auto qs = queries();
  std::size_t i = 0;
  for (auto _ : st) {
    const auto r = cb.rank(qs[i++ % qs.size()]);
    const MergedBehavior m = cb.merge(r, 3);
    benchmark::DoNotOptimize(m.b.values.data());
  }
}
BENCHMARK(BM_RankAllAndMergeK3)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_RankTop3AndMerge(benchmark::State& st) {  // what infer() does: a partial sort
  const CaseBase& cb = caseBase();
  const auto qs = queries();
  std::size_t i = 0;
  for (auto _ : st) {
    const auto r = cb.rank(qs[i++ % qs.size()], 3);
    const MergedBehavior m = cb.merge(r, 3);
    benchmark::DoNotOptimize(m.b.values.data());
  }
}
BENCHMARK(BM_RankTop3AndMerge)->Unit(benchmark::kMillisecond);

void BM_RetainOne(benchmark::State& st) {
  CaseBase cb = CaseBase::build(config(), experiences());
  Experience e = experiences().front();
  std::size_t i = 0;
  for (auto _ : st) {
    e.p[0] = 0.001 * static_cast<double>(i++ % 100);
    benchmark::DoNotOptimize(cb.retain(e));
  }
}
BENCHMARK(BM_RetainOne)->Unit(benchmark::kMicrosecond);

// The same knowledge base in a SQLite library file (written once, outside the timing).
void BM_ConfiguratorFromSqlite43k(benchmark::State& st) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "ebba_bench_case_base.ebba").string();
  std::filesystem::remove(path);
  {
    BehaviorLibrary lib = BehaviorLibrary::create(path, config());
    lib.storeAll(experiences());
  }
  const BehaviorLibrary lib = BehaviorLibrary::open(path);
  for (auto _ : st) {
    const auto c = CaseBasedConfigurator::fromLibrary(lib, "sim");
    benchmark::DoNotOptimize(c.caseBase("walk", "cpg")->caseCount());
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_ConfiguratorFromSqlite43k)->Unit(benchmark::kMillisecond)->Iterations(3);

template <typename F>
double medianMs(int runs, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f(i);
    t.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void printSummary() {
  const auto& es = experiences();
  const double build = medianMs(9, [&](int) {
    CaseBase cb = CaseBase::build(config(), es);
    benchmark::DoNotOptimize(cb.caseCount());
  });
  const CaseBase& cb = caseBase();
  const auto qs = queries();
  const double rank = medianMs(101, [&](int i) {
    const auto r = cb.rank(qs[static_cast<std::size_t>(i) % qs.size()]);
    benchmark::DoNotOptimize(cb.merge(r, 3).b.values.data());
  });
  std::vector<double> v(kSortSize);
  const double base = medianMs(101, [&](int i) {
    for (int k = 0; k < kSortSize; ++k) v[k] = static_cast<double>((k * 7919 + i) % kSortSize);
    std::sort(v.begin(), v.end());
  });
  // Loading: the same knowledge base from a SQLite library file (written once, untimed).
  const std::string path =
      (std::filesystem::temp_directory_path() / "ebba_bench_case_base_summary.ebba").string();
  std::filesystem::remove(path);
  {
    BehaviorLibrary lib = BehaviorLibrary::create(path, config());
    lib.storeAll(es);
  }
  const double fromFile = medianMs(3, [&](int) {
    const BehaviorLibrary lib = BehaviorLibrary::open(path);
    const auto c = CaseBasedConfigurator::fromLibrary(lib, "sim");
    benchmark::DoNotOptimize(c.caseBase("walk", "cpg")->caseCount());
  });
  std::filesystem::remove(path);
  std::printf(
      "\ncase base of %lld experiences, %zu behaviors, %zu context evaluations\n"
      "  build in memory   median %8.2f ms   target <= 500 ms  (%.0fx the baseline sort)\n"
      "  build from SQLite median %8.2f ms   (open, read and build; thesis 21 s)\n"
      "  rank + merge      median %8.3f ms   target <= 5 ms, thesis 0.84 s  (%.1fx the baseline "
      "sort %.3f ms)\n",
      static_cast<long long>(cb.experienceCount()), cb.caseCount(), cb.contextEvaluationCount(),
      build, build / base, fromFile, rank, rank / base, base);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  printSummary();
  return 0;
}
