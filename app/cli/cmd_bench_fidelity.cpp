// ebba bench fidelity: how the walking figures depend on the physics step and the quickstep
// iterations, against a converged reference (the exact LCP stepper at a small step by default),
// and what a simulated second costs at each setting. Both robots walk straight at a fixed
// velocity with their default behavior (thesis 3.3.3, eq. 3.9 gives the expected velocity);
// the figures are those of `ebba walk` plus the cycle means of ssm, dsa and power (eq. 3.13,
// 3.14) and the deepest contact penetration. A setting is "within" when every figure is
// within --tolerance of the reference (relative, with an absolute floor for figures near zero),
// or within the reference's own repeatability where that is larger (the exact stepper at half
// the reference step: a chaotic figure such as the quadruped's heading drift moves more than
// 5 % between two converged runs), and the falls are equal.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <optional>

#include "app/cli/bench_stats.h"
#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/station/scenario.h"
#include "app/station/station.h"
#include "app/station/walk_stats.h"
#include "core/input_error.h"

namespace ebba::app {
namespace {

struct Figures {
  double vx = 0.0, vx_ratio = 0.0;  // mean forward velocity (m/s) and its ratio to eq. 3.9
  double drift_deg = 0.0, ssm = 0.0, dsa = 0.0, power = 0.0, penetration_mm = 0.0;
  double rms_roll_pitch_deg = 0.0;
  int falls = 0, cycles = 0;
  bool diverged = false;
  double cpu_per_sim_s = 0.0;
};

Figures walk(const std::string& robot, const std::string& track, const sim::PhysicsParams& p,
             double seconds, std::uint64_t seed) {
  const Scenario sc = loadScenario(robot, track);
  StationOptions opt;
  opt.sim.physics = p;
  opt.sim.seed = seed;
  opt.reset_on_failure = false;  // the raw falls, as ebba walk reports them
  Station st(sc, opt);
  st.setVelocity({robot == "hexapod" ? 0.1 : 0.05, 0.0, 0.0});
  double ssm = 0.0, dsa = 0.0, power = 0.0;
  int n = 0;
  st.addExperienceListener([&](Station&, const adaptation::Experience& e) {
    using F = adaptation::PerformanceFeature;
    ssm += e.p[static_cast<int>(F::ssm)];
    dsa += e.p[static_cast<int>(F::dsa)];
    power += e.p[static_cast<int>(F::power)];
    ++n;
  });
  WalkStats stats(st, false);
  const long long steps = std::llround(seconds / p.step_s);
  const double c0 = threadCpuSeconds();
  bool ok = true;
  for (long long i = 0; i < steps && ok; ++i) {
    ok = st.step();
    if (i % st.controlEvery() == 0) stats.sample(st);
  }
  Figures f;
  f.cpu_per_sim_s = (threadCpuSeconds() - c0) / std::max(st.time(), 1e-9);
  const Eigen::Vector3d v = stats.meanVelocity();
  const double theo = control::theoreticalVelocity(st.controller().appliedBehavior()).vx;
  f.vx = v.x();
  f.vx_ratio = theo != 0.0 ? v.x() / theo : 0.0;
  f.drift_deg = stats.headingDriftDeg(st);
  f.rms_roll_pitch_deg = stats.rmsRollPitchDeg();
  f.falls = st.status().falls;
  f.cycles = n;
  f.diverged = !ok;
  if (n > 0) {
    f.ssm = ssm / n;
    f.dsa = dsa / n;
    f.power = power / n;
  }
  f.penetration_mm = st.simulation().maxPenetration() * 1000.0;
  return f;
}

// Relative deviation from the reference, with an absolute floor for figures near zero.
double deviation(double value, double ref, double floor) {
  return std::abs(value - ref) / std::max(std::abs(ref), floor);
}

// The walking figures compared with the reference: velocity, drift, ssm, dsa, power,
// penetration. Figures near zero are compared against a floor instead (1 cm/s, 1 deg of drift,
// 1 cm of ssm, 1 deg of dsa, 1 W, 1 mm of penetration).
using Deviations = std::array<double, 6>;
Deviations deviations(const Figures& f, const Figures& r) {
  return {deviation(f.vx, r.vx, 0.01),      deviation(f.drift_deg, r.drift_deg, 1.0),
          deviation(f.ssm, r.ssm, 0.01),    deviation(f.dsa, r.dsa, 1.0),
          deviation(f.power, r.power, 1.0), deviation(f.penetration_mm, r.penetration_mm, 1.0)};
}

struct FidelityOptions {
  double seconds = 40.0;
  std::vector<std::string> robots, tracks;
  std::vector<double> iterations, steps_ms;
  double tolerance = 0.05;
  sim::PhysicsParams ref;  // the reference: the physics options with a ref- prefix
  // The quickstep rows' physics but for their step and iterations: the reference's velocity
  // loop, --sor, --warm-start and --sweep-order.
  sim::PhysicsParams rows;
  std::uint64_t seed = 0;  // the sensor noise's seed of every run
  bool json = false;
};

FidelityOptions parseFidelity(const std::vector<std::string>& argv) {
  Args args(argv, "bench fidelity");
  FidelityOptions o;
  o.seconds = args.num("seconds", 40.0, 2.001, 1e4);
  o.robots = args.list("robots", "hexapod,quadruped");
  o.tracks = args.list("tracks", "flat,drc");
  o.iterations = args.numList("iterations", "10,20,40,80", 1, 10000);
  o.steps_ms = args.numList("steps-ms", "0.5,1,2", 1e-3, 10.0);
  o.tolerance = args.num("tolerance", 0.05, 0.0, 10.0);
  const std::string refStepper = args.str("ref-stepper", "exact");
  if (refStepper != "exact" && refStepper != "quickstep")
    throw InputError("bench fidelity: --ref-stepper must be quickstep or exact");
  o.ref.stepper = refStepper == "quickstep" ? sim::Stepper::QuickStep : sim::Stepper::Exact;
  o.ref.step_s = args.num("ref-step", 0.0005, 1e-6, 0.01);
  o.ref.iterations = static_cast<int>(args.integer("ref-iterations", 200, 1, 10000));
  o.ref.servo_damping = args.num("servo-damping", o.ref.servo_damping);
  o.rows.servo_damping = o.ref.servo_damping;
  o.rows.sor_w = args.num("sor", o.rows.sor_w);
  o.rows.warm_start = args.onOff("warm-start", false);
  o.rows.sweep_order = sweepOrderArg(args, "sweep-order", o.rows.sweep_order, "bench fidelity");
  checkWarmStart(o.rows, "bench fidelity");
  o.seed = static_cast<std::uint64_t>(args.integer("seed", 0, 0, (1LL << 53)));
  o.json = args.flag("json");
  args.finish();
  for (const double it : o.iterations) {
    if (it != std::floor(it))
      throw InputError("bench fidelity: --iterations must be whole numbers");
  }
  return o;
}

struct FidelityRow {
  std::string robot, track;
  sim::PhysicsParams physics;
  Figures figures;
  bool reference = false;
  double deviation_over_allowed = 0.0;  // the worst walking figure's deviation / its allowance
  bool within = false;
};

struct FidelityResult {
  std::vector<FidelityRow> rows;
  std::optional<std::pair<double, int>> cheapest;  // step (s), iterations within everywhere
};

// One robot on one track: the reference, its repeatability (the exact stepper at half the
// step: a figure that moves more than the tolerance between the two, a chaotic heading drift,
// is allowed that much) and every quickstep setting, each row handed to `onRow` as it ends.
std::vector<FidelityRow> compareOnTrack(const FidelityOptions& o, const std::string& robot,
                                        const std::string& track,
                                        const std::function<void(const FidelityRow&)>& onRow) {
  const Figures r = walk(robot, track, o.ref, o.seconds, o.seed);
  sim::PhysicsParams half = o.ref;
  half.step_s = o.ref.step_s / 2.0;
  const Figures r2 = walk(robot, track, half, o.seconds, o.seed);
  Deviations allowed = deviations(r2, r);
  for (double& a : allowed) a = std::max(a, o.tolerance);
  std::vector<FidelityRow> rows;
  auto add = [&](const sim::PhysicsParams& p, const Figures& f, bool isRef) {
    FidelityRow row{robot, track, p, f, isRef, 0.0, false};
    const Deviations d = deviations(f, r);
    for (size_t i = 0; i < d.size(); ++i)
      row.deviation_over_allowed = std::max(row.deviation_over_allowed, d[i] / allowed[i]);
    row.within = !f.diverged && f.falls == r.falls && row.deviation_over_allowed <= 1.0;
    if (onRow) onRow(row);
    rows.push_back(row);
  };
  add(o.ref, r, true);
  add(half, r2, true);
  for (const double ms : o.steps_ms) {
    for (const double it : o.iterations) {
      sim::PhysicsParams p = o.rows;
      p.step_s = ms / 1000.0;
      p.iterations = static_cast<int>(it);
      add(p, walk(robot, track, p, o.seconds, o.seed), false);
    }
  }
  return rows;
}

FidelityResult computeFidelity(const FidelityOptions& o,
                               const std::function<void(const FidelityRow&)>& onRow) {
  FidelityResult res;
  // Settings within the tolerance for every robot and track: the candidates for the default.
  std::map<std::pair<double, int>, bool> allWithin;
  std::map<std::pair<double, int>, double> cost;
  for (const std::string& robot : o.robots) {
    for (const std::string& track : o.tracks) {
      for (const FidelityRow& row : compareOnTrack(o, robot, track, onRow)) {
        res.rows.push_back(row);
        if (row.reference) continue;
        const auto key = std::make_pair(row.physics.step_s, row.physics.iterations);
        allWithin[key] = (allWithin.count(key) ? allWithin[key] : true) && row.within;
        cost[key] += row.figures.cpu_per_sim_s;
      }
    }
  }
  double bestCost = 1e300;  // the cheapest setting within the tolerance everywhere
  for (const auto& [key, ok] : allWithin) {
    if (ok && cost[key] < bestCost) {
      bestCost = cost[key];
      res.cheapest = key;
    }
  }
  return res;
}

nlohmann::json rowJson(const FidelityRow& row) {
  const Figures& f = row.figures;
  return {{"robot", row.robot},
          {"track", row.track},
          {"reference", row.reference},
          {"stepper", stepperName(row.physics.stepper)},
          {"step_s", row.physics.step_s},
          {"iterations", row.physics.iterations},
          {"warm_start", row.physics.warm_start},
          {"sweep_order", sweepOrderName(row.physics.sweep_order)},
          {"servo_damping", row.physics.servo_damping},
          {"velocity_mps", f.vx},
          {"velocity_over_eq_3_9", f.vx_ratio},
          {"heading_drift_deg", f.drift_deg},
          {"ssm_m", f.ssm},
          {"dsa_deg", f.dsa},
          {"power_w", f.power},
          {"falls", f.falls},
          {"max_penetration_mm", f.penetration_mm},
          {"rms_roll_pitch_deg", f.rms_roll_pitch_deg},
          {"cycles", f.cycles},
          {"diverged", f.diverged},
          {"cpu_s_per_sim_s", f.cpu_per_sim_s},
          {"deviation_over_allowed", row.deviation_over_allowed},
          {"within_tolerance", row.within}};
}

void printFidelityHeader() {
  std::printf("%-9s %-5s %-9s %6s %5s %8s %7s %8s %7s %6s %7s %5s %7s %9s %7s %5s\n", "robot",
              "track", "stepper", "step", "iter", "vx", "vx/3.9", "drift", "ssm", "dsa", "power",
              "falls", "pen_mm", "cpu/sim_s", "dev/tol", "ok");
}

void printFidelityRow(const FidelityRow& row) {
  const Figures& f = row.figures;
  const sim::PhysicsParams& p = row.physics;
  std::printf(
      "%-9s %-5s %-9s %6.2f %5d %8.4f %7.3f %8.2f %7.4f %6.2f %7.1f %5d %7.2f %9.4f %7.2f %5s\n",
      row.robot.c_str(), row.track.c_str(), stepperName(p.stepper).c_str(), p.step_s * 1000.0,
      p.stepper == sim::Stepper::Exact ? 0 : p.iterations, f.vx, f.vx_ratio, f.drift_deg, f.ssm,
      f.dsa, f.power, f.falls, f.penetration_mm, f.cpu_per_sim_s, row.deviation_over_allowed,
      row.reference ? "ref" : (row.within ? "yes" : "no"));
  std::fflush(stdout);
}

int benchFidelity(const std::vector<std::string>& argv) {
  const FidelityOptions o = parseFidelity(argv);
  if (!o.json) printFidelityHeader();
  const FidelityResult res =
      computeFidelity(o, o.json ? std::function<void(const FidelityRow&)>() : printFidelityRow);
  if (o.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const FidelityRow& row : res.rows) rows.push_back(rowJson(row));
    nlohmann::json out = {{"rows", rows}, {"seconds", o.seconds}, {"tolerance", o.tolerance}};
    if (res.cheapest) {
      out["cheapest_within"] = {{"step_s", res.cheapest->first},
                                {"iterations", res.cheapest->second}};
    }
    std::cout << out.dump(2) << std::endl;
  } else if (res.cheapest) {
    std::printf("cheapest setting within %.0f %% everywhere: --step %g --iterations %d%s%s\n",
                o.tolerance * 100.0, res.cheapest->first, res.cheapest->second,
                o.rows.warm_start ? " --warm-start on" : "",
                o.rows.sweep_order == sim::SweepOrder::Trunk ? " --sweep-order trunk" : "");
  } else {
    std::printf("no setting is within %.0f %% everywhere\n", o.tolerance * 100.0);
  }
  return 0;
}

}  // namespace

EBBA_BENCH("fidelity",
           "walking figures per physics step and quickstep iterations against a converged "
           "reference, both robots on flat and drc [--seconds S=40] [--robots hexapod,quadruped] "
           "[--tracks flat,drc] [--iterations 10,20,40,80] [--steps-ms 0.5,1,2] "
           "[--ref-stepper exact|quickstep] [--ref-step S=0.0005] [--ref-iterations N=200] "
           "[--tolerance F=0.05] [--servo-damping D] [--sor W=1.3] [--warm-start on|off=off] "
           "[--sweep-order creation|trunk=creation] [--seed N=0] [--json]",
           benchFidelity);

}  // namespace ebba::app
