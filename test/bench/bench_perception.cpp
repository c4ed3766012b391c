// Cost of sensed perception (thesis 3.5) on real scans: the hexapod's tilting laser over drc's
// step, one full sweep (40 scans). Inserting one scan into the multi-level surface map, and
// sampling the traversable surface of one context region; the baseline of the same run is the
// walking Station (physics, control, ground-truth evaluation) over 0.1 s, the simulated time in
// which the pipeline inserts one scan and samples two regions (README: Measured figures).
#include <benchmark/benchmark.h>

#include <vector>

#include "adaptation/surface_map.h"
#include "app/station/scenario.h"
#include "app/station/station.h"
#include "sim/range_sensor.h"
#include "sim/simulation.h"

namespace {

using namespace ebba;

struct Sweep {
  std::vector<std::vector<Eigen::Vector3d>> scans;  // the returns of each scan, world frame
  double variance = 0.0;                            // range noise at 2 m
  double period_s = 0.1;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
};

const Sweep& sweep() {
  static const Sweep s = [] {
    Sweep out;
    const app::Scenario sc = app::loadScenario("hexapod", "drc");
    sim::SimulationOptions o;
    o.seed = 1;
    sim::Simulation simulation(sc.robot, sc.track, o);
    simulation.placeRobot(4.0, 0.0, 0.0);
    sim::RangeSensors sensors(simulation, 1);
    const RangeSensorSpec& spec = sensors.sensor(0).spec();
    out.period_s = 1.0 / spec.rate_hz;
    const double sigma = spec.noise_sigma_m + 2.0 * spec.noise_sigma_per_m;
    out.variance = sigma * sigma;
    while (simulation.time() < 4.0) {
      simulation.step();
      for (const sim::RangeScan& scan : sensors.poll()) {
        std::vector<Eigen::Vector3d> hits;
        for (size_t i = 0; i < scan.points.size(); ++i) {
          if (scan.hit[i]) hits.push_back(scan.points[i]);
        }
        out.scans.push_back(std::move(hits));
      }
    }
    out.base = simulation.robot().groundTruth().position;
    return out;
  }();
  return s;
}

adaptation::SurfaceMap filledMap() {
  adaptation::SurfaceMap map;
  for (const auto& scan : sweep().scans) map.insert(scan, sweep().variance, 0.0);
  return map;
}

// Time per scan inserted into a map that already holds the sweep (the steady state of a walk).
void BM_MapInsertScan(benchmark::State& st) {
  adaptation::SurfaceMap map = filledMap();
  const auto& scans = sweep().scans;
  size_t k = 0;
  long long points = 0;
  for (auto _ : st) {
    const auto& scan = scans[k++ % scans.size()];
    map.insert(scan, sweep().variance, 1.0);
    points += static_cast<long long>(scan.size());
  }
  st.SetItemsProcessed(points);
}
BENCHMARK(BM_MapInsertScan);

// One context region (0.8 x 0.6 m, the hexapod's footprint and margin) of the traversable
// surface ahead of the robot; the pipeline samples two every 0.1 s.
void BM_SampleTraversable(benchmark::State& st) {
  const adaptation::SurfaceMap map = filledMap();
  const adaptation::TraversableOptions t;
  const Eigen::Vector3d from(sweep().base.x(), sweep().base.y(), 0.0);
  const Eigen::Vector2d ahead(sweep().base.x() + 0.8, sweep().base.y());
  for (auto _ : st) {
    const ElevationGrid g = map.sampleTraversable(from, ahead, 0.0, 0.8, 0.6, 0.08, t);
    benchmark::DoNotOptimize(g.heights.data());
  }
}
BENCHMARK(BM_SampleTraversable);

// The baseline: 0.1 s of the walking station (physics, control, ground-truth evaluation).
void BM_Baseline_StationTenthSecond(benchmark::State& st) {
  app::Station station(app::loadScenario("hexapod", "drc"));
  station.setVelocity({0.1, 0.0, 0.0});
  station.run(1.0);
  for (auto _ : st) station.run(0.1);
}
BENCHMARK(BM_Baseline_StationTenthSecond)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
