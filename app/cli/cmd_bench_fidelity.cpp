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
#include <iostream>
#include <sstream>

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
             double seconds) {
  const Scenario sc = loadScenario(robot, track);
  StationOptions opt;
  opt.sim.physics = p;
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

std::vector<double> numList(const std::string& s, const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !(v > 0.0)) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      throw InputError("bench fidelity: --" + option + ": '" + item + "' is not a positive number");
    }
  }
  if (out.empty()) throw InputError("bench fidelity: --" + option + " is empty");
  return out;
}

std::vector<std::string> strList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

int benchFidelity(const std::vector<std::string>& argv) {
  Args args(argv, "bench fidelity");
  const double seconds = args.num("seconds", 40.0);
  const std::vector<std::string> robots = strList(args.str("robots", "hexapod,quadruped"));
  const std::vector<std::string> tracks = strList(args.str("tracks", "flat,drc"));
  const std::vector<double> iterations =
      numList(args.str("iterations", "10,20,40,80"), "iterations");
  const std::vector<double> steps_ms = numList(args.str("steps-ms", "0.5,1,2"), "steps-ms");
  const double tolerance = args.num("tolerance", 0.05);
  // The reference: the physics options with a ref- prefix.
  sim::PhysicsParams ref;
  ref.stepper = sim::Stepper::Exact;
  ref.step_s = args.num("ref-step", 0.0005);
  ref.iterations = static_cast<int>(args.integer("ref-iterations", 200));
  ref.servo_damping = args.num("servo-damping", ref.servo_damping);
  const double sor = args.num("sor", ref.sor_w);
  const std::string refStepper = args.str("ref-stepper", "exact");
  const bool json = args.flag("json");
  args.finish();
  if (!(seconds > 2.0) || seconds > 1e4)
    throw InputError("bench fidelity: --seconds must be in (2, 1e4]");
  if (refStepper == "quickstep") {
    ref.stepper = sim::Stepper::QuickStep;
  } else if (refStepper != "exact") {
    throw InputError("bench fidelity: --ref-stepper must be quickstep or exact");
  }
  if (!(ref.step_s > 0.0) || ref.step_s > 0.01)
    throw InputError("bench fidelity: --ref-step must be in (0, 0.01] s");
  if (ref.iterations < 1 || ref.iterations > 10000)
    throw InputError("bench fidelity: --ref-iterations must be 1..10000");
  for (const double it : iterations) {
    if (it != std::floor(it) || it > 10000)
      throw InputError("bench fidelity: --iterations must be whole numbers <= 10000");
  }
  for (const double ms : steps_ms) {
    if (ms > 10.0) throw InputError("bench fidelity: --steps-ms must be <= 10");
  }

  nlohmann::json rows = nlohmann::json::array();
  if (!json) {
    std::printf("%-9s %-5s %-9s %6s %5s %8s %7s %8s %7s %6s %7s %5s %7s %9s %7s %5s\n", "robot",
                "track", "stepper", "step", "iter", "vx", "vx/3.9", "drift", "ssm", "dsa", "power",
                "falls", "pen_mm", "cpu/sim_s", "dev/tol", "ok");
  }
  // Settings within the tolerance for every robot and track: the candidates for the default.
  std::map<std::pair<double, int>, bool> allWithin;
  std::map<std::pair<double, int>, double> cost;
  for (const std::string& robot : robots) {
    for (const std::string& track : tracks) {
      const Figures r = walk(robot, track, ref, seconds);
      // The reference's own repeatability: the exact stepper at half its step. A figure that
      // moves more than the tolerance between the two (a chaotic heading drift) is allowed
      // that much.
      sim::PhysicsParams half = ref;
      half.step_s = ref.step_s / 2.0;
      const Figures r2 = walk(robot, track, half, seconds);
      auto deviations = [&](const Figures& f) {
        // Figures near zero are compared against a floor instead (1 cm/s, 1 deg of drift, 1 cm
        // of ssm, 1 deg of dsa, 1 W, 1 mm of penetration).
        return std::array<double, 6>{
            deviation(f.vx, r.vx, 0.01),      deviation(f.drift_deg, r.drift_deg, 1.0),
            deviation(f.ssm, r.ssm, 0.01),    deviation(f.dsa, r.dsa, 1.0),
            deviation(f.power, r.power, 1.0), deviation(f.penetration_mm, r.penetration_mm, 1.0)};
      };
      std::array<double, 6> allowed = deviations(r2);
      for (double& a : allowed) a = std::max(a, tolerance);
      auto emit = [&](const sim::PhysicsParams& p, const Figures& f, bool isRef) {
        // The worst deviation over the walking figures as a fraction of what it is allowed.
        const std::array<double, 6> d = deviations(f);
        double dev = 0.0;
        for (size_t i = 0; i < d.size(); ++i) dev = std::max(dev, d[i] / allowed[i]);
        const bool within = !f.diverged && f.falls == r.falls && dev <= 1.0;
        const std::string stepper = stepperName(p.stepper);
        rows.push_back({{"robot", robot},
                        {"track", track},
                        {"reference", isRef},
                        {"stepper", stepper},
                        {"step_s", p.step_s},
                        {"iterations", p.iterations},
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
                        {"deviation_over_allowed", dev},
                        {"within_tolerance", within}});
        if (!json) {
          std::printf(
              "%-9s %-5s %-9s %6.2f %5d %8.4f %7.3f %8.2f %7.4f %6.2f %7.1f %5d %7.2f %9.4f "
              "%7.2f %5s\n",
              robot.c_str(), track.c_str(), stepper.c_str(), p.step_s * 1000.0,
              p.stepper == sim::Stepper::Exact ? 0 : p.iterations, f.vx, f.vx_ratio, f.drift_deg,
              f.ssm, f.dsa, f.power, f.falls, f.penetration_mm, f.cpu_per_sim_s, dev,
              isRef ? "ref" : (within ? "yes" : "no"));
          std::fflush(stdout);
        }
        return within;
      };
      emit(ref, r, true);
      emit(half, r2, true);
      for (const double ms : steps_ms) {
        for (const double it : iterations) {
          sim::PhysicsParams p;
          p.stepper = sim::Stepper::QuickStep;
          p.servo_damping = ref.servo_damping;
          p.sor_w = sor;
          p.step_s = ms / 1000.0;
          p.iterations = static_cast<int>(it);
          const Figures f = walk(robot, track, p, seconds);
          const auto key = std::make_pair(p.step_s, p.iterations);
          const bool w = emit(p, f, false);
          allWithin[key] = (allWithin.count(key) ? allWithin[key] : true) && w;
          cost[key] += f.cpu_per_sim_s;
        }
      }
    }
  }
  // The cheapest setting within the tolerance everywhere.
  std::pair<double, int> best{0.0, 0};
  double bestCost = 1e300;
  for (const auto& [key, ok] : allWithin) {
    if (ok && cost[key] < bestCost) {
      bestCost = cost[key];
      best = key;
    }
  }
  if (json) {
    nlohmann::json out = {{"rows", rows}, {"seconds", seconds}, {"tolerance", tolerance}};
    if (best.second > 0)
      out["cheapest_within"] = {{"step_s", best.first}, {"iterations", best.second}};
    std::cout << out.dump(2) << std::endl;
  } else if (best.second > 0) {
    std::printf("cheapest setting within %.0f %% everywhere: --step %g --iterations %d\n",
                tolerance * 100.0, best.first, best.second);
  } else {
    std::printf("no setting is within %.0f %% everywhere\n", tolerance * 100.0);
  }
  return 0;
}

}  // namespace

EBBA_BENCH("fidelity",
           "walking figures per physics step and quickstep iterations against a converged "
           "reference, both robots on flat and drc [--seconds S=40] [--robots hexapod,quadruped] "
           "[--tracks flat,drc] [--iterations 10,20,40,80] [--steps-ms 0.5,1,2] "
           "[--ref-stepper exact|quickstep] [--ref-step S=0.0005] [--ref-iterations N=200] "
           "[--tolerance F=0.05] [--json]",
           benchFidelity);

}  // namespace ebba::app
