// Speed of the case-based configurator (thesis 5.1, 5.2) on a synthetic knowledge base of the
// size of CSA_Full (Table 4.1: 42,981 experiences of 13,141 behaviors): building the case base
// (target 500 ms), one rank + k-NN merge (target 5 ms median; thesis: 0.84 s), and building from
// a SQLite library file. The baseline is a std::sort of 13,000 doubles in the same run.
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

namespace {

using namespace ebba::adaptation;

constexpr int kBehaviors = 13000;
constexpr int kExperiences = 43000;

const LibraryConfig& config() {
  static const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::shippedFile("hexapod"));
  return c;
}

// 13,000 random behaviors (every parameter uniform within its limits), each evaluated 3 or 4
// times in one to three of eight terrain contexts; performance a smooth function plus noise.
const std::vector<Experience>& experiences() {
  static const std::vector<Experience> es = [] {
    SplitMix64 rng(42);
    const auto& schema = config().behavior;
    const Context terrains[8] = {{0, 0, 0, 0},        {10, 0, 0.02, 10}, {-15, 5, 0.05, 20},
                                 {0, 20, 0.1, 40},    {30, 0, 0.0, 5},   {0, 0, 0.2, 60},
                                 {-30, -10, 0.3, 80}, {5, 5, 0.15, 30}};
    std::vector<Experience> out;
    out.reserve(kExperiences);
    for (int i = 0; i < kBehaviors; ++i) {
      ebba::control::Behavior b;
      for (int p = 0; p < ebba::control::kBehaviorSize; ++p) {
        const auto& l = schema.limits(p);
        b[p] = l.min + rng.uniform() * (l.max - l.min);
      }
      const int evals = 3 + (i % 10 < 3 ? 1 : 0);  // 3.3 on average, topped up below
      const int base = static_cast<int>(rng.below(8));
      for (int k = 0; k < evals && static_cast<int>(out.size()) < kExperiences; ++k) {
        Experience e;
        e.b = b;
        e.z = terrains[(base + static_cast<int>(rng.below(3))) % 8];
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
        e.operator_name = "auto";
        e.session = "s1";
        e.track = "synthetic";
        e.wall_time = "2024-05-01T12:00:00.000Z";
        e.cycle_duration = 2.0;
        out.push_back(e);
      }
    }
    while (static_cast<int>(out.size()) < kExperiences) {  // top up with re-evaluations
      Experience e = out[out.size() % kBehaviors];
      e.z = terrains[out.size() % 8];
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
  std::vector<double> src(kBehaviors);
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
  std::vector<double> v(kBehaviors);
  const double base = medianMs(101, [&](int i) {
    for (int k = 0; k < kBehaviors; ++k) v[k] = static_cast<double>((k * 7919 + i) % kBehaviors);
    std::sort(v.begin(), v.end());
  });
  std::printf(
      "\ncase base of %lld experiences, %zu behaviors, %zu context evaluations\n"
      "  build          median %8.2f ms   target <= 500 ms  (%.0fx the baseline sort)\n"
      "  rank + merge   median %8.3f ms   target <= 5 ms, thesis 0.84 s  (%.1fx the baseline "
      "sort %.3f ms)\n",
      static_cast<long long>(cb.experienceCount()), cb.caseCount(), cb.contextEvaluationCount(),
      build, build / base, rank, rank / base, base);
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
