// Speed of the leg kinematics (control/leg_chain.h) on the hexapod's front left leg: forward
// kinematics, Jacobian, IK warm-started along a walking-like foot path (1 mm per solve) and cold
// from the stand pose, and the whole-robot IK and COM (control/robot_kinematics.h).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "control/leg_chain.h"
#include "control/robot_kinematics.h"
#include "core/resources.h"
#include "core/robot_description.h"

namespace {

using namespace ebba::control;

const ebba::RobotDescription& hexapod() {
  static const ebba::RobotDescription r =
      ebba::loadRobotDescription(ebba::resolveRobotDir("hexapod"));
  return r;
}

// Points on an ellipse around the stand foot position (6 cm x 4 cm, 1 mm apart), like a
// step cycle.
std::vector<Eigen::Vector3d> footPath(const LegChain& c) {
  const Eigen::Vector3d stand = c.footPosition(c.standPose());
  std::vector<Eigen::Vector3d> path;
  const int n = 314;  // circumference ~ 0.31 m at 1 mm
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    path.push_back(
        stand + Eigen::Vector3d(0.06 * std::cos(a), 0.01 * std::sin(a), 0.02 + 0.04 * std::sin(a)));
  }
  return path;
}

// Reachable targets: FK of random angles within +-0.4 rad of the stand pose (and the limits).
std::vector<Eigen::Vector3d> nearStandTargets(const LegChain& c) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 1000; ++i) {
    Eigen::VectorXd q = c.standPose();
    for (int k = 0; k < c.dof(); ++k) q[k] += u(rng);
    out.push_back(c.footPosition(c.clampToLimits(q)));
  }
  return out;
}

void BM_FootPosition(benchmark::State& state) {
  const LegChain c(hexapod(), 0);
  Eigen::VectorXd q = c.standPose();
  for (auto _ : state) {
    q[1] += 1e-9;
    benchmark::DoNotOptimize(c.footPosition(q));
  }
}
BENCHMARK(BM_FootPosition);

void BM_Jacobian(benchmark::State& state) {
  const LegChain c(hexapod(), 0);
  Eigen::VectorXd q = c.standPose();
  for (auto _ : state) {
    q[1] += 1e-9;
    benchmark::DoNotOptimize(c.jacobian(q));
  }
}
BENCHMARK(BM_Jacobian);

// Warm start: each solve starts from the previous solution, the target 1 mm further on.
void BM_IkWarmStart(benchmark::State& state) {
  const LegChain c(hexapod(), 0);
  const std::vector<Eigen::Vector3d> path = footPath(c);
  LegVector q = c.inverse(path[0], c.standPose()).q;
  size_t i = 0;
  long iterations = 0, failed = 0;
  for (auto _ : state) {
    const IkResult r = c.solveInPlace(path[i], q);
    iterations += r.iterations;
    failed += !r.converged;
    i = (i + 1) % path.size();
  }
  state.counters["iter/solve"] = benchmark::Counter(double(iterations) / state.iterations());
  state.counters["failed"] = double(failed);
}
BENCHMARK(BM_IkWarmStart);

// The same through the allocating interface (IkResult::q is a VectorXd).
void BM_IkWarmStartVectorXd(benchmark::State& state) {
  const LegChain c(hexapod(), 0);
  const std::vector<Eigen::Vector3d> path = footPath(c);
  Eigen::VectorXd q = c.inverse(path[0], c.standPose()).q;
  size_t i = 0;
  for (auto _ : state) {
    IkResult r = c.inverse(path[i], q);
    q.swap(r.q);
    i = (i + 1) % path.size();
  }
}
BENCHMARK(BM_IkWarmStartVectorXd);

// Cold start from the stand pose to targets up to +-0.4 rad per joint away.
void BM_IkColdStart(benchmark::State& state) {
  const LegChain c(hexapod(), 0);
  const std::vector<Eigen::Vector3d> targets = nearStandTargets(c);
  const LegVector stand = c.standPose();
  size_t i = 0;
  long iterations = 0, failed = 0;
  for (auto _ : state) {
    LegVector q = stand;
    const IkResult r = c.solveInPlace(targets[i], q);
    iterations += r.iterations;
    failed += !r.converged;
    i = (i + 1) % targets.size();
  }
  state.counters["iter/solve"] = benchmark::Counter(double(iterations) / state.iterations());
  state.counters["failed"] = double(failed);
}
BENCHMARK(BM_IkColdStart);

// Unreachable target (1 m beside the hip): the solver's worst case before it gives up.
void BM_IkUnreachable(benchmark::State& state) {
  const LegChain c(hexapod(), 0);
  const Eigen::Vector3d target = c.footPosition(c.standPose()) + Eigen::Vector3d(0, 1.0, 0);
  const LegVector stand = c.standPose();
  for (auto _ : state) {
    LegVector q = stand;
    benchmark::DoNotOptimize(c.solveInPlace(target, q));
  }
}
BENCHMARK(BM_IkUnreachable);

// All six legs, warm-started, each on its own foot path.
void BM_RobotInverseWarm(benchmark::State& state) {
  const RobotKinematics kin(hexapod());
  std::vector<std::vector<Eigen::Vector3d>> paths;
  for (int l = 0; l < kin.legCount(); ++l) paths.push_back(footPath(kin.leg(l)));
  std::vector<double> q = kin.standPose();
  std::vector<Eigen::Vector3d> targets(kin.legCount());
  size_t i = 0;
  for (auto _ : state) {
    for (int l = 0; l < kin.legCount(); ++l) targets[l] = paths[l][(i + 50 * l) % paths[l].size()];
    benchmark::DoNotOptimize(kin.inverse(targets, q));
    i = (i + 1) % paths[0].size();
  }
}
BENCHMARK(BM_RobotInverseWarm);

void BM_CenterOfMass(benchmark::State& state) {
  const RobotKinematics kin(hexapod());
  std::vector<double> q = kin.standPose();
  for (auto _ : state) {
    q[1] += 1e-9;
    benchmark::DoNotOptimize(kin.centerOfMass(q));
  }
}
BENCHMARK(BM_CenterOfMass);

}  // namespace

BENCHMARK_MAIN();
