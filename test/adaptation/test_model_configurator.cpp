// PerformanceModel and ModelBasedConfigurator (thesis 6.1, eq. 6.5) on a synthetic performance
// function with a known optimum: velocity_x = 2 step_length_x / t_cycle, power with an interior
// minimum in step_length_z, both with noise.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>

#include "adaptation/model_based_configurator.h"
#include "adaptation/performance_model.h"
#include "control/velocity_helper.h"
#include "core/input_error.h"
#include "kb_test_util.h"

namespace ebba::adaptation {
namespace {

using control::Param;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const int kVx = static_cast<int>(PerformanceFeature::velocity_x);
const int kPower = static_cast<int>(PerformanceFeature::power);

// The quadruped library with three adaptable parameters.
LibraryConfig synthConfig() {
  LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("quadruped"));
  c.adaptable.fill(false);
  c.adaptable[static_cast<int>(Param::step_length_x)] = true;  // [-0.25, 0.25]
  c.adaptable[static_cast<int>(Param::t_cycle)] = true;        // [2, 8]
  c.adaptable[static_cast<int>(Param::step_length_z)] = true;  // [0.04, 0.2]
  return c;
}

// The true p(b, z) without noise.
Performance truth(const control::Behavior& b, const Context& z) {
  const double slx = b[Param::step_length_x], tc = b[Param::t_cycle];
  const double slz = b[Param::step_length_z], sx = z[0];
  Performance p{};
  p[kVx] = 2.0 * slx / tc * (1.0 - sx / 100.0);
  p[1] = 0.0;
  p[2] = 0.0;
  p[3] = 0.42;
  p[4] = 0.4;
  p[5] = 0.1 + 0.3 * (slz - 0.04);
  p[6] = 30.0;
  p[kPower] = 40.0 + 320.0 / tc + 1000.0 * slx * slx + 3000.0 * (slz - 0.12) * (slz - 0.12) +
              2.0 * std::fabs(sx);
  p[8] = 1.0 + 0.5 * slz;
  p[9] = 1.0 + 4.0 / tc;
  return p;
}

// Experiences uniform over the adaptable limits (t_cycle from tc_min), slope_x in [-10, 10].
std::vector<Experience> synthExperiences(const LibraryConfig& c, int n, double tc_min,
                                         unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Experience> es;
  for (int i = 0; i < n; ++i) {
    Experience e;
    e.robot = "quadruped";
    e.setup = "sim";
    e.action = "walk";
    e.motion_controller = "cpg";
    e.b = c.behavior.defaults();
    e.b[Param::step_length_x] = -0.25 + 0.5 * u(rng);
    e.b[Param::t_cycle] = tc_min + (8.0 - tc_min) * u(rng);
    e.b[Param::step_length_z] = 0.04 + 0.16 * u(rng);
    e.z = {-10.0 + 20.0 * u(rng), 0.0, 0.0, 0.0};
    e.p = truth(e.b, e.z);
    for (int f = 0; f < kPerformanceSize; ++f) {
      const auto& l = c.performance_limits[f];
      e.p[f] += 0.01 * (l.max - l.min) * noise(rng);  // 1 % of the range
    }
    es.push_back(e);
  }
  return es;
}

PerformanceModelOptions testOptions() {
  PerformanceModelOptions o;
  o.sogpr.delta_min = 0.1;
  return o;
}

const PerformanceModel& denseModel() {
  static const PerformanceModel m = [] {
    PerformanceModel pm(synthConfig(), testOptions());
    const ModelTrainReport r = pm.train(synthExperiences(pm.config(), 800, 2.0, 7));
    EXPECT_EQ(r.used, 800);
    EXPECT_TRUE(r.hyper_optimized);
    return pm;
  }();
  return m;
}

// Data only for t_cycle >= 4.5 s. The fitted lengthscale of the smooth synthetic function is
// long (about 1.7 normalized units) and makes SOGPR confident far beyond the data; a fixed
// short one makes the region without data plainly uncertain.
const PerformanceModel& partialModel() {
  static const PerformanceModel m = [] {
    PerformanceModelOptions o = testOptions();
    o.optimize_hyper = false;
    o.hyper.signal_std = 0.3;
    o.hyper.noise_std = 0.02;
    o.hyper.lengthscales.setConstant(1, 0.4);
    PerformanceModel pm(synthConfig(), o);
    pm.train(synthExperiences(pm.config(), 600, 4.5, 11));
    return pm;
  }();
  return m;
}

Performance commandedVx(double v) {
  Performance a;
  a.fill(kNaN);
  a[kVx] = v;
  return a;
}

std::array<double, kPerformanceSize> weights(double wv, double wp) {
  std::array<double, kPerformanceSize> w{};
  w[kVx] = wv;
  w[kPower] = wp;
  return w;
}

// The true cost (squared error, no uncertainty) of a behavior.
double trueCost(const LibraryConfig& c, const control::Behavior& b, double v, double wv,
                double wp) {
  const Performance p = truth(b, {0, 0, 0, 0});
  const double ev = c.normalizePerformance(kVx, p[kVx]) - c.normalizePerformance(kVx, v);
  const double ep = c.normalizePerformance(kPower, p[kPower]);  // target: the lower limit
  return wv * ev * ev + wp * ep * ep;
}

// The true optimum by grid search over the three adaptable parameters.
control::Behavior trueOptimum(const LibraryConfig& c, double v, double wv, double wp) {
  control::Behavior best = c.behavior.defaults(), b = best;
  double best_c = 1e9;
  for (int i = 0; i <= 200; ++i) {
    for (int j = 0; j <= 120; ++j) {
      for (int k = 0; k <= 32; ++k) {
        b[Param::step_length_x] = -0.25 + 0.5 * i / 200.0;
        b[Param::t_cycle] = 2.0 + 6.0 * j / 120.0;
        b[Param::step_length_z] = 0.04 + 0.16 * k / 32.0;
        const double cost = trueCost(c, b, v, wv, wp);
        if (cost < best_c) {
          best_c = cost;
          best = b;
        }
      }
    }
  }
  return best;
}

void expectNearOptimum(const ConfiguratorResult& r, const LibraryConfig& c) {
  const control::Behavior opt = trueOptimum(c, 0.1, 1.0, 0.3);
  const double c_opt = trueCost(c, opt, 0.1, 1.0, 0.3);
  EXPECT_LT(trueCost(c, r.behavior, 0.1, 1.0, 0.3), c_opt + 0.003);
  EXPECT_NEAR(r.behavior[Param::step_length_x], opt[Param::step_length_x], 0.025);
  EXPECT_NEAR(r.behavior[Param::t_cycle], opt[Param::t_cycle], 0.5);
  EXPECT_NEAR(r.behavior[Param::step_length_z], opt[Param::step_length_z], 0.02);
  EXPECT_NEAR(truth(r.behavior, {0, 0, 0, 0})[kVx], truth(opt, {0, 0, 0, 0})[kVx], 0.01);
}

TEST(PerformanceModel, PredictsTheSyntheticFunction) {
  const PerformanceModel& m = denseModel();
  EXPECT_EQ(m.inputDim(), 3 + kContextSize);
  EXPECT_EQ(m.sogpr().size(), m.sogpr().budget());
  control::Behavior b = m.config().behavior.defaults();
  b[Param::step_length_x] = 0.15;
  b[Param::t_cycle] = 5.0;
  b[Param::step_length_z] = 0.1;
  const Context z{3.0, 0, 0, 0};
  const PerformancePrediction p = m.predict(b, z);
  const Performance t = truth(b, z);
  EXPECT_NEAR(p.mean[kVx], t[kVx], 0.01);
  EXPECT_NEAR(p.mean[kPower], t[kPower], 12.0);
  EXPECT_GT(p.std[kPower], 0.0);
  EXPECT_NEAR(p.std[kPower] / (360.0), p.std[kVx] / 0.25, 1e-12);  // one shared kernel
}

TEST(PerformanceModel, SkipsNonFiniteAndRejectsOtherRobots) {
  PerformanceModel m(synthConfig(), testOptions());
  std::vector<Experience> es = synthExperiences(m.config(), 30, 2.0, 3);
  es[4].p[kPower] = kNaN;
  const ModelTrainReport r = m.train(es);
  EXPECT_EQ(r.used, 29);
  EXPECT_EQ(r.skipped, 1);
  EXPECT_TRUE(r.hyper_optimized);  // at the end: >= hyper_min_samples elements
  EXPECT_FALSE(m.learn(es[4]));
  EXPECT_TRUE(m.learn(es[5]));
  Experience other = es[0];
  other.robot = "hexapod";
  EXPECT_THROW(m.learn(other), InputError);
}

TEST(ModelBasedConfigurator, FindsTheKnownOptimumWithCmaes) {
  const PerformanceModel& m = denseModel();
  ModelBasedConfigurator conf(m);
  const ConfiguratorResult r = conf.solve("walk", commandedVx(0.1), {0, 0, 0, 0}, weights(1, 0.3));
  expectNearOptimum(r, m.config());
  EXPECT_TRUE(r.converged) << toString(r.stop);
  EXPECT_GT(r.evaluations, 0);
  EXPECT_NEAR(r.cost.total, r.cost.error + r.cost.uncertainty, 1e-15);
  EXPECT_GT(r.cost.uncertainty, 0.0);
  EXPECT_NEAR(r.target[kVx], 0.1, 1e-15);
  EXPECT_EQ(r.target[kPower], 40.0);  // minimize: the lower limit
  EXPECT_EQ(r.target[static_cast<int>(PerformanceFeature::ssm)], 0.25);  // maximize: upper
  EXPECT_TRUE(std::isnan(r.target[static_cast<int>(PerformanceFeature::velocity_y)]));
}

TEST(ModelBasedConfigurator, FindsTheKnownOptimumWithPso) {
  const PerformanceModel& m = denseModel();
  ConfiguratorOptions o;
  o.optimizer = ConfiguratorOptimizer::Pso;
  ModelBasedConfigurator conf(m, o);
  const ConfiguratorResult r = conf.solve("walk", commandedVx(0.1), {0, 0, 0, 0}, weights(1, 0.3));
  expectNearOptimum(r, m.config());
  EXPECT_TRUE(r.converged) << toString(r.stop);
}

TEST(ModelBasedConfigurator, WithoutUncertaintyFindsTheSameOptimumOnDenseData) {
  ConfiguratorOptions o;
  o.use_uncertainty = false;
  ModelBasedConfigurator conf(denseModel(), o);
  const ConfiguratorResult r = conf.solve("walk", commandedVx(0.1), {0, 0, 0, 0}, weights(1, 0.3));
  EXPECT_EQ(r.cost.uncertainty, 0.0);
  expectNearOptimum(r, denseModel().config());
}

TEST(ModelBasedConfigurator, UncertaintyKeepsTheBehaviorNearTheData) {
  // Commanded 0.2 m/s needs t_cycle <= 2.5 s; the data has t_cycle >= 4.5 s only.
  const PerformanceModel& m = partialModel();
  ConfiguratorOptions with, without;
  without.use_uncertainty = false;
  const auto w = weights(1, 0);
  const ConfiguratorResult ru =
      ModelBasedConfigurator(m, with).solve("walk", commandedVx(0.2), {0, 0, 0, 0}, w);
  const ConfiguratorResult rn =
      ModelBasedConfigurator(m, without).solve("walk", commandedVx(0.2), {0, 0, 0, 0}, w);
  ConfiguratorOptions strong;
  strong.uncertainty_weight = 10;
  const ConfiguratorResult rs =
      ModelBasedConfigurator(m, strong).solve("walk", commandedVx(0.2), {0, 0, 0, 0}, w);
  // Each minimizes its own cost: eq. 6.1 trades error only, eq. 6.5 pays for uncertainty.
  EXPECT_LE(rn.cost.error, ru.cost.error + 1e-6);
  EXPECT_LT(ru.predicted.variance, rn.predicted.variance);
  EXPECT_LT(rn.behavior[Param::t_cycle], 4.5);  // eq. 6.1 extrapolates out of the data
  EXPECT_GT(ru.behavior[Param::t_cycle], rn.behavior[Param::t_cycle] + 0.05);
  // A heavier uncertainty weight keeps it (near) where the data is.
  EXPECT_LT(rs.predicted.variance, ru.predicted.variance);
  EXPECT_GT(rs.behavior[Param::t_cycle], 4.0);
}

TEST(ModelBasedConfigurator, RespectsLimitsAndKeepsNonAdaptableDefaults) {
  const PerformanceModel& m = denseModel();
  const LibraryConfig& c = m.config();
  // An unreachable command pushes the parameters to their limits.
  ConfiguratorOptions o;
  o.use_uncertainty = false;
  for (double v : {0.2, -0.05}) {
    const ConfiguratorResult r =
        ModelBasedConfigurator(m, o).solve("walk", commandedVx(v * 3), {0, 0, 0, 0}, weights(1, 0));
    const control::Behavior d = c.behavior.defaults();
    for (int i = 0; i < control::kBehaviorSize; ++i) {
      const auto& l = c.behavior.limits(i);
      EXPECT_GE(r.behavior[i], l.min) << control::paramInfo()[i].name;
      EXPECT_LE(r.behavior[i], l.max) << control::paramInfo()[i].name;
      if (!c.adaptable[i]) {
        EXPECT_EQ(r.behavior[i], d[i]) << control::paramInfo()[i].name;
      }
    }
  }
}

TEST(ModelBasedConfigurator, BudgetsAndBadInput) {
  ConfiguratorOptions o;
  o.max_evaluations = 30;
  ModelBasedConfigurator conf(denseModel(), o);
  const ConfiguratorResult r = conf.solve("walk", commandedVx(0.1), {0, 0, 0, 0}, weights(1, 0.3));
  EXPECT_EQ(r.stop, StopReason::MaxEvaluations);
  EXPECT_FALSE(r.converged);
  EXPECT_LE(r.evaluations, 30 + 20);  // at most one generation over
  EXPECT_THROW(conf.solve("fly", commandedVx(0.1), {0, 0, 0, 0}, weights(1, 0)), InputError);
  EXPECT_THROW(conf.solve("walk", commandedVx(0.1), {0, 0, 0, 0}, weights(-1, 0)), InputError);
  // evaluate() agrees with the solution's cost.
  const CostTerms c =
      conf.evaluate(r.behavior, "walk", commandedVx(0.1), {0, 0, 0, 0}, weights(1, 0.3));
  EXPECT_NEAR(c.total, r.cost.total, 1e-12);
}

TEST(ModelBasedConfigurator, AbsoluteErrorUsesTheStd) {
  ConfiguratorOptions o;
  o.error = ErrorFunction::Absolute;
  ModelBasedConfigurator conf(denseModel(), o);
  const ConfiguratorResult r = conf.solve("walk", commandedVx(0.1), {0, 0, 0, 0}, weights(1, 0.3));
  EXPECT_NEAR(r.cost.uncertainty, 1.3 * std::sqrt(r.predicted.variance), 1e-12);
  EXPECT_NEAR(truth(r.behavior, {0, 0, 0, 0})[kVx], 0.1, 0.015);
}

// With the step lengths from the command (the autonomous mode's eq39 source) the search varies
// the other parameters and predicts each candidate as eq. 3.9 applies it. The synthetic robot
// walks at 2 step_length_x / t_cycle, eq. 3.9 assumes 1 / ((1 - t_shift) t_cycle): the free
// search's choice, once eq. 3.9 has replaced its step length, is far from the best applied one.
TEST(ModelBasedConfigurator, WithTheStepLengthsFromTheCommandItSearchesTheAppliedBehavior) {
  const PerformanceModel& m = denseModel();
  const LibraryConfig& c = m.config();
  ConfiguratorOptions o;
  o.step_lengths_from_command = true;
  const ModelBasedConfigurator conf(m, o);
  const Performance a = commandedVx(0.1);
  const Context z{0, 0, 0, 0};
  const auto w = weights(1, 0.3);
  const control::VelocityCommand cmd{0.1, 0.0, 0.0};
  const ConfiguratorResult r = conf.solve("walk", a, z, w);
  EXPECT_TRUE(r.converged) << toString(r.stop);
  const control::Behavior eq39 = control::behaviorForVelocity(r.behavior, cmd, c.behavior);
  EXPECT_NEAR(r.behavior[Param::step_length_x], eq39[Param::step_length_x], 1e-12);
  EXPECT_EQ(conf.applied(r.behavior, a)[Param::step_length_x], r.behavior[Param::step_length_x]);
  EXPECT_NEAR(conf.evaluate(r.behavior, "walk", a, z, w).total, r.cost.total, 1e-12);
  // The true optimum of the applied behaviors, by grid search over t_cycle and step_length_z.
  double best = 1e9;
  for (int j = 0; j <= 240; ++j) {
    for (int k = 0; k <= 32; ++k) {
      control::Behavior b = c.behavior.defaults();
      b[Param::t_cycle] = 2.0 + 6.0 * j / 240.0;
      b[Param::step_length_z] = 0.04 + 0.16 * k / 32.0;
      best = std::min(best,
                      trueCost(c, control::behaviorForVelocity(b, cmd, c.behavior), 0.1, 1.0, 0.3));
    }
  }
  const double as_applied = trueCost(c, r.behavior, 0.1, 1.0, 0.3);
  EXPECT_LT(as_applied, best + 0.003);
  const ConfiguratorResult free = ModelBasedConfigurator(m).solve("walk", a, z, w);
  const double free_applied =
      trueCost(c, control::behaviorForVelocity(free.behavior, cmd, c.behavior), 0.1, 1.0, 0.3);
  EXPECT_GT(free_applied, as_applied + 0.01) << free_applied << " vs " << as_applied;
  // Without a command for velocity_x the step length is searched as before.
  const ConfiguratorResult open = conf.solve("walk", commandedVx(kNaN), z, weights(0, 1));
  EXPECT_EQ(conf.applied(open.behavior, commandedVx(kNaN)), open.behavior);
}

TEST(PerformanceModel, SaveLoadRoundTripPredictsIdentically) {
  test::TempDir dir;
  const PerformanceModel& m = denseModel();
  const std::string path = dir.file("walk.model");
  m.save(path);
  const PerformanceModel l = PerformanceModel::load(path, "quadruped");
  EXPECT_EQ(l.adaptable(), m.adaptable());
  EXPECT_EQ(l.sogpr().size(), m.sogpr().size());
  EXPECT_TRUE(l.hyperOptimized());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    control::Behavior b = m.config().behavior.defaults();
    b[Param::step_length_x] = -0.25 + 0.5 * u(rng);
    b[Param::t_cycle] = 2.0 + 6.0 * u(rng);
    const Context z{-10 + 20 * u(rng), 0, 0, 0};
    const PerformancePrediction a = m.predict(b, z), c = l.predict(b, z);
    for (int f = 0; f < kPerformanceSize; ++f) {
      const double range =
          m.config().performance_limits[f].max - m.config().performance_limits[f].min;
      EXPECT_NEAR(a.mean[f], c.mean[f], 1e-9 * range);
      EXPECT_NEAR(a.std[f], c.std[f], 1e-9 * range);
    }
  }
  l.checkLayout(m.config(), "test");  // same layout: no throw
}

TEST(PerformanceModel, AnotherLayoutIsAnError) {
  test::TempDir dir;
  const PerformanceModel& m = denseModel();
  const std::string path = dir.file("walk.model");
  m.save(path);
  // Another robot.
  try {
    PerformanceModel::load(path, "hexapod");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot 'quadruped', expected 'hexapod'"),
              std::string::npos)
        << e.what();
  }
  // A library with other adaptable parameters.
  LibraryConfig other = synthConfig();
  other.adaptable[static_cast<int>(Param::turn_rate)] = true;
  EXPECT_THROW(m.checkLayout(other, "lib"), InputError);
  // A header whose inputs do not match the stored configuration.
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "inputs step_length_x";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "inputs step_length_y");
  const std::string bad = dir.file("bad.model");
  std::ofstream(bad, std::ios::binary) << text;
  EXPECT_THROW(PerformanceModel::load(bad), InputError);
  // A bare SOGPR file and a truncated model file.
  const std::string bare = dir.file("bare.sogpr");
  m.sogpr().save(bare);
  EXPECT_THROW(PerformanceModel::load(bare), InputError);
  std::ofstream(dir.file("short.model"), std::ios::binary) << text.substr(0, text.size() / 2);
  EXPECT_THROW(PerformanceModel::load(dir.file("short.model")), InputError);
}

TEST(PerformanceModel, SliceShapeAndUncertaintyGrowsAwayFromTheData) {
  const PerformanceModel& m = partialModel();
  control::Behavior base = m.config().behavior.defaults();
  base[Param::step_length_x] = 0.1;
  const auto s = m.slice(static_cast<int>(Param::t_cycle), 25, base, {0, 0, 0, 0});
  ASSERT_EQ(s.size(), 25u);
  EXPECT_DOUBLE_EQ(s.front().value, 2.0);
  EXPECT_DOUBLE_EQ(s.back().value, 8.0);
  EXPECT_DOUBLE_EQ(s[12].value, 5.0);
  // Data only at t_cycle >= 4.5: std at 2 s well above std at 6 s.
  EXPECT_GT(s.front().prediction.std[kVx], 3.0 * s[16].prediction.std[kVx]);
  for (std::size_t i = 1; i < 8; ++i)  // grows monotonically leaving the data
    EXPECT_GT(s[i - 1].prediction.std[kVx], s[i].prediction.std[kVx]);
  EXPECT_THROW(m.slice(static_cast<int>(Param::turn_rate), 10, base, {0, 0, 0, 0}), InputError);
  EXPECT_THROW(m.slice(static_cast<int>(Param::t_cycle), 1, base, {0, 0, 0, 0}), InputError);
}

}  // namespace
}  // namespace ebba::adaptation

namespace ebba::adaptation {
namespace {

// A step up ahead in the state context: the foot lift is searched from the obstacle's height
// plus the clearance, though the model (trained on flat ground only) predicts the least power
// at a lift of 0.12 m; without a step, or with the clearance off, the optimum is the model's.
TEST(ModelBasedConfigurator, TheFootLiftClearsTheStepAhead) {
  const PerformanceModel& m = denseModel();
  const auto lift = [&](double obstacle, double clearance) {
    ConfiguratorOptions o;
    o.obstacle_clearance_m = clearance;
    return ModelBasedConfigurator(m, o)
        .solve("walk", commandedVx(0.1), {0, 0, obstacle, 0}, weights(1, 0.3))
        .behavior[Param::step_length_z];
  };
  EXPECT_NEAR(lift(0.0, 0.05), 0.12, 0.02);   // no step: the model's optimum
  EXPECT_NEAR(lift(-0.1, 0.05), 0.12, 0.02);  // a step down is no obstacle to the swing
  EXPECT_GE(lift(0.1, 0.05), 0.15 - 1e-9);
  EXPECT_LT(lift(0.1, 0.05), 0.17);          // at the bound, the model's optimum below it
  EXPECT_NEAR(lift(0.1, -1.0), 0.12, 0.02);  // off: the thesis' search over the whole range
  // Beyond the limit (0.2 m): the largest lift there is.
  EXPECT_NEAR(lift(0.3, 0.05), 0.2, 1e-9);
}

}  // namespace
}  // namespace ebba::adaptation
