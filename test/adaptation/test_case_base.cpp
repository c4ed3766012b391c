// CaseBase and CaseBasedConfigurator (thesis 5.1, 5.2): binning, running statistics and eq. 5.1,
// similarities of eqs. 5.2-5.6 and the merge of eq. 5.7 against hand-computed numbers, retain,
// minimum evaluations, forgetting, several motion controllers, and prioritization files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "adaptation/case_based_configurator.h"
#include "adaptation/knowledge_base.h"
#include "core/input_error.h"
#include "kb_test_util.h"

namespace ebba::adaptation {
namespace {

using control::Param;
using test::sampleExperience;
using test::TempDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const LibraryConfig& hexapodConfig() {
  static const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("hexapod"));
  return c;
}

// The hexapod with a second motion controller for walking (thesis 4.2).
LibraryConfig twoControllerConfig() {
  LibraryConfig c = hexapodConfig();
  c.motion_controllers.push_back({"free_gait", "a second, incompatible walking controller"});
  for (auto& a : c.actions) {
    if (a.name == "walk") a.motion_controllers.push_back("free_gait");
  }
  return c;
}

control::Behavior behavior(double t_cycle, double step_length_x) {
  control::Behavior b = hexapodConfig().behavior.defaults();
  b[Param::t_cycle] = t_cycle;
  b[Param::step_length_x] = step_length_x;
  return b;
}

// Performance in the feature order: vx, vy, vrot, body_height, body_width, ssm, dsa, power,
// epd, vibration.
Performance perf(double vx, double ssm, double epd, double vib) {
  return {vx, 0.0, 0.0, 0.22, 0.8, ssm, 30.0, 120.0, epd, vib};
}

Experience makeExp(const control::Behavior& b, const Context& z, const Performance& p) {
  Experience e = sampleExperience(0, b);
  e.z = z;
  e.p = p;
  return e;
}

// velocity_x 0.1 and velocity_rot 0 commanded, the rest of Table 5.2's path following.
CaseQuery pathQuery(const Context& z) {
  Performance commanded;
  commanded.fill(kNaN);
  commanded[0] = 0.1;
  commanded[2] = 0.0;
  CaseQuery q;
  q.a = hexapodConfig().targetValues("walk", commanded);
  q.z = z;
  q.w = Prioritization::preset("path_following").w;
  return q;
}

TEST(CaseBase, BinsEqualWidthsAndEdgesOutsideTheLimits) {
  const CaseBase cb(hexapodConfig());
  // slope_x [-35, 35], slope_y [-35, 35], obstacle_height [-0.1, 0.4], roughness [0, 100].
  using B = std::array<std::uint16_t, kContextSize>;
  EXPECT_EQ(cb.binOf({-34.0, 0.0, 0.01, 0.0}), (B{0, 5, 2, 0}));
  EXPECT_EQ(cb.binOf({-35.0, 34.9, 0.39, 99.9}), (B{0, 9, 9, 9}));
  EXPECT_EQ(cb.binOf({35.0, 20.0, 0.4, 100.0}), (B{9, 7, 9, 9}));    // the upper limit: last bin
  EXPECT_EQ(cb.binOf({-90.0, 90.0, -1.0, 250.0}), (B{0, 9, 0, 9}));  // outside: edge bins
  EXPECT_DOUBLE_EQ(cb.binCenter(0, 5), 3.5);
  EXPECT_DOUBLE_EQ(cb.binCenter(3, 0), 5.0);
  EXPECT_DOUBLE_EQ(cb.binCenter(2, 9), 0.375);

  CaseBaseOptions o;
  o.bins = {11, 10, 5, 2};  // thesis 5.3: eleven bins
  const CaseBase c11(hexapodConfig(), o);
  EXPECT_EQ(c11.binOf({0.0, 0.0, 0.01, 49.0}), (B{5, 5, 1, 0}));
  EXPECT_NEAR(c11.binCenter(0, 5), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(c11.binCenter(3, 1), 75.0);
  o.bins[0] = 0;
  EXPECT_THROW(CaseBase(hexapodConfig(), o), InputError);
}

TEST(CaseBase, RunningStatisticsAndEq51Variance) {
  CaseBase cb(hexapodConfig());
  const control::Behavior b = behavior(2.0, 0.1);
  const double vx[] = {0.1, 0.2, 0.4, 0.05, 0.3};
  for (double v : vx) EXPECT_TRUE(cb.retain(makeExp(b, {0, 0, 0.01, 0}, perf(v, 0.1, 0.9, 0.5))));
  // The same behavior in another bin: a second context evaluation of the same case.
  EXPECT_TRUE(cb.retain(makeExp(b, {20, 0, 0.01, 0}, perf(0.3, 0.1, 0.9, 0.5))));
  ASSERT_EQ(cb.caseCount(), 1u);
  EXPECT_EQ(cb.contextEvaluationCount(), 2u);
  EXPECT_EQ(cb.experienceCount(), 6);
  const Case& c = cb.at(0);
  EXPECT_EQ(c.contexts, 2);
  EXPECT_EQ(c.evaluations, 6);
  const ContextEvaluation& e = cb.evaluation(c.first);
  EXPECT_EQ(e.counter, 5);
  // Direct: mean 1.05 / 5 = 0.21, mean of squares (0.01 + 0.04 + 0.16 + 0.0025 + 0.09) / 5.
  const double mean = 0.21, sq = 0.3025 / 5.0;
  EXPECT_NEAR(e.mean[0], mean, 1e-12);
  EXPECT_NEAR(e.mean_sq[0], sq, 1e-12);
  EXPECT_NEAR(e.variance(0), sq - mean * mean, 1e-12);
  // The population variance computed directly from the values.
  double var = 0.0;
  for (double v : vx) var += (v - mean) * (v - mean) / 5.0;
  EXPECT_NEAR(e.variance(0), var, 1e-12);
  EXPECT_NEAR(e.variance(7), 0.0, 1e-9);  // power was always 120
  EXPECT_EQ(cb.evaluation(e.next).counter, 1);
  EXPECT_EQ(cb.evaluation(e.next).next, -1);
  // A non-finite behavior or context is not retained.
  control::Behavior bad = b;
  bad[0] = kNaN;
  EXPECT_FALSE(cb.retain(makeExp(bad, {0, 0, 0, 0}, perf(0.1, 0.1, 0.9, 0.5))));
  EXPECT_FALSE(cb.retain(makeExp(b, {kNaN, 0, 0, 0}, perf(0.1, 0.1, 0.9, 0.5))));
  EXPECT_EQ(cb.experienceCount(), 6);
}

TEST(CaseBase, NonFiniteFeaturesKeepTheirOwnCount) {
  CaseBase cb(hexapodConfig());
  const control::Behavior b = behavior(2.0, 0.1);
  Performance p = perf(0.1, 0.1, 0.9, 0.5);
  p[6] = kNaN;  // dsa not measured in the first cycle
  cb.retain(makeExp(b, {0, 0, 0, 0}, p));
  const ContextEvaluation& e = cb.evaluation(0);
  EXPECT_TRUE(std::isnan(e.mean[6]));
  EXPECT_TRUE(std::isnan(e.variance(6)));
  p[6] = 20.0;
  cb.retain(makeExp(b, {0, 0, 0, 0}, p));
  EXPECT_EQ(cb.evaluation(0).mean[6], 20.0);
  EXPECT_EQ(cb.evaluation(0).n[6], 1);
  EXPECT_EQ(cb.evaluation(0).n[0], 2);
}

TEST(CaseBase, MaxCounterDownWeightsOldEvaluations) {
  CaseBaseOptions o;
  o.max_counter = 2;
  CaseBase cb(hexapodConfig(), o);
  const control::Behavior b = behavior(2.0, 0.1);
  for (double power : {100.0, 200.0, 400.0}) {
    Performance p = perf(0.1, 0.1, 0.9, 0.5);
    p[7] = power;
    cb.retain(makeExp(b, {0, 0, 0, 0}, p));
  }
  const ContextEvaluation& e = cb.evaluation(0);
  EXPECT_EQ(e.counter, 2);
  EXPECT_EQ(e.evaluations, 3);
  // 100, 200 -> mean 150, squares 25000; then 400 with weight 1/2: 275 and 92500.
  EXPECT_DOUBLE_EQ(e.mean[7], 275.0);
  EXPECT_DOUBLE_EQ(e.mean_sq[7], 92500.0);
  EXPECT_DOUBLE_EQ(e.variance(7), 92500.0 - 275.0 * 275.0);
}

// Three cases: A (two context evaluations), B and C, for the hand computations below.
CaseBase tinyCaseBase(const LibraryConfig& config = hexapodConfig()) {
  CaseBase cb(config);
  cb.retain(makeExp(behavior(2.0, 0.1), {0, 0, 0.01, 0}, perf(0.1, 0.1, 0.9, 0.5)));     // A
  cb.retain(makeExp(behavior(3.0, 0.05), {0, 0, 0.01, 0}, perf(0.2, 0.3, 0.5, 0.2)));    // B
  cb.retain(makeExp(behavior(2.0, 0.1), {20, 0, 0.01, 0}, perf(0.3, 0.4, 0.1, 0.1)));    // A again
  cb.retain(makeExp(behavior(4.0, 0.2), {-20, 0, 0.32, 52}, perf(0.1, 0.1, 0.9, 0.5)));  // C
  return cb;
}

TEST(CaseBase, SimilaritiesMatchHandComputedEq52To56) {
  const CaseBase cb = tinyCaseBase();
  ASSERT_EQ(cb.caseCount(), 3u);
  const CaseQuery q = pathQuery({0, 0, 0, 0});  // normalized z = (0.5, 0.5, 0.2, 0)
  // Eq. 5.4, w_z = 1: bins (5, 5, 2, 0) have normalized centers (0.55, 0.55, 0.25, 0.05).
  const double sz_near = 1.0 - (0.0025 + 0.0025 + 0.0025 + 0.0025) / 4.0;
  // Bins (7, 5, 2, 0): slope_x center 0.75.
  const double sz_far_a = 1.0 - (0.0625 + 0.0025 + 0.0025 + 0.0025) / 4.0;
  // Bins (2, 5, 8, 5): centers (0.25, 0.55, 0.85, 0.55).
  const double sz_c = 1.0 - (0.0625 + 0.0025 + 0.4225 + 0.3025) / 4.0;
  const Case& a = cb.at(0);
  EXPECT_NEAR(cb.contextSimilarity(q, cb.evaluation(a.first)), sz_near, 1e-12);
  EXPECT_NEAR(cb.contextSimilarity(q, cb.evaluation(cb.evaluation(a.first).next)), sz_far_a, 1e-12);
  // Eq. 5.6, Table 5.2 weights; velocity_y is not commanded, so sum w = 0.8+1+0.1+0.1+0.1.
  // Normalized targets: vx 0.4, vrot 0.5, ssm 1 (maximize), epd 0, vibration 0 (minimize).
  // A: vx 0.4, vrot 0.5, ssm 0.2, epd 0.225, vib 0.05.
  const double sa_a = 1.0 - (0.1 * 0.64 + 0.1 * 0.050625 + 0.1 * 0.0025) / 2.1;
  // B: vx 0.6, ssm 0.6, epd 0.125, vib 0.02.
  const double sa_b = 1.0 - (0.8 * 0.04 + 0.1 * 0.16 + 0.1 * 0.015625 + 0.1 * 0.0004) / 2.1;
  EXPECT_NEAR(cb.actionSimilarity(q, perf(0.1, 0.1, 0.9, 0.5)), sa_a, 1e-12);

  const auto r = cb.rank(q);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].case_index, 1);  // B
  EXPECT_EQ(r[1].case_index, 0);  // A, with its near context evaluation (eq. 5.3)
  EXPECT_EQ(r[2].case_index, 2);  // C: good performance, far context
  EXPECT_NEAR(r[0].s_a, sa_b, 1e-12);
  EXPECT_NEAR(r[0].s_z, sz_near, 1e-12);
  EXPECT_NEAR(r[0].s_c, sa_b * sz_near, 1e-12);  // eq. 5.2
  EXPECT_EQ(r[1].evaluation, a.first);
  EXPECT_NEAR(r[1].s_a, sa_a, 1e-12);
  EXPECT_NEAR(r[1].s_c, sa_a * sz_near, 1e-12);
  EXPECT_NEAR(r[2].s_z, sz_c, 1e-12);
  EXPECT_NEAR(r[2].s_c, sa_a * sz_c, 1e-12);
  EXPECT_EQ(cb.rank(q, 2).size(), 2u);
  EXPECT_EQ(cb.rank(q, 2)[1].case_index, 0);

  // Near z = (20, 0, 0, 0) A's second evaluation is the most similar: ê switches, and with it
  // the performance (vx 0.3 -> 0.8, ssm 0.8, epd 0.025, vib 0.01).
  const CaseQuery q2 = pathQuery({20, 0, 0, 0});  // normalized slope_x 55/70
  const auto r2 = cb.rank(q2);
  const auto ia = std::find_if(r2.begin(), r2.end(), [](auto& x) { return x.case_index == 0; });
  ASSERT_NE(ia, r2.end());
  EXPECT_EQ(ia->evaluation, cb.evaluation(a.first).next);
  const double d = 55.0 / 70.0 - 0.75;
  EXPECT_NEAR(ia->s_z, 1.0 - (d * d + 0.0025 * 3) / 4.0, 1e-12);
  EXPECT_NEAR(ia->s_a, 1.0 - (0.8 * 0.16 + 0.1 * 0.04 + 0.1 * 0.000625 + 0.1 * 0.0001) / 2.1,
              1e-12);
}

// CaseQuery::context_exponent: s_c = s_a s_z^g. A case evaluated on a 30 deg descent that walks
// slower than commanded against one evaluated on a 10 deg descent that walks as commanded: for
// a query at 30 deg, eq. 5.2 (g = 1) prefers the other slope's case (s_a 0.992, s_z 0.979
// against 0.950 and 0.998), g = 20 the case of its own slope.
TEST(CaseBase, AContextExponentSharpensTheContextSimilarity) {
  CaseBase cb(hexapodConfig());
  cb.retain(makeExp(behavior(3.0, 0.08), {-30, 0, 0.01, 0}, perf(0.05, 0.05, 1.5, 1.0)));  // A
  cb.retain(makeExp(behavior(2.0, 0.1), {-10, 0, 0.01, 0}, perf(0.1, 0.3, 0.5, 0.2)));     // B
  CaseQuery q = pathQuery({-30, 0, 0.01, 0});
  const auto plain = cb.rank(q);
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_EQ(plain[0].case_index, 1);  // B: the other slope's case
  EXPECT_GT(plain[0].s_z, 0.9);       // eq. 5.4 hardly tells the contexts apart
  EXPECT_NEAR(plain[0].s_c, plain[0].s_a * plain[0].s_z, 1e-12);
  q.context_exponent = 20.0;
  const auto sharp = cb.rank(q);
  ASSERT_EQ(sharp.size(), 2u);
  EXPECT_EQ(sharp[0].case_index, 0);  // A: the descent's own case
  for (const RankedCase& r : sharp) {
    const RankedCase& same = plain[0].case_index == r.case_index ? plain[0] : plain[1];
    EXPECT_DOUBLE_EQ(r.s_z, same.s_z);  // the similarities themselves are eq. 5.4's
    EXPECT_NEAR(r.s_c, r.s_a * std::pow(r.s_z, 20.0), 1e-12);
  }
}

TEST(CaseBase, WeightsTargetsAndOutOfRangeValues) {
  const CaseBase cb = tinyCaseBase();
  CaseQuery q = pathQuery({0, 0, 0, 0});
  // A measured value beyond the limits counts as the limit: velocity_x 1.0 -> 1 (not 2.2).
  Performance p = perf(1.0, 0.5, 0.0, 0.0);
  EXPECT_NEAR(cb.actionSimilarity(q, p), 1.0 - 0.8 * 0.36 / 2.1, 1e-12);
  // A feature never measured is the worst error.
  p[0] = kNaN;
  EXPECT_NEAR(cb.actionSimilarity(q, p), 1.0 - 0.8 / 2.1, 1e-12);
  // Context weights: only slope_x counts.
  q.w_z = {1, 0, 0, 0};
  EXPECT_NEAR(cb.contextSimilarity(q, cb.evaluation(2)), 1.0 - 0.0625, 1e-12);
  q.w[0] = -1.0;
  EXPECT_THROW(cb.rank(q), InputError);
  q = pathQuery({kNaN, 0, 0, 0});
  EXPECT_THROW(cb.rank(q), InputError);
}

TEST(CaseBase, KnnMergeOfEq57OnlyMovesAdaptableParameters) {
  LibraryConfig config = hexapodConfig();
  config.adaptable.fill(true);
  config.adaptable[static_cast<int>(Param::step_length_x)] = false;
  const CaseBase cb = tinyCaseBase(config);
  const CaseQuery q = pathQuery({0, 0, 0, 0});
  const auto r = cb.rank(q);
  // K = 2: B (t_cycle 3) and A (t_cycle 2), weighted by their s_c.
  const double sz = 1.0 - 0.01 / 4.0;
  const double sc_b = (1.0 - 0.0496025 / 2.1) * sz, sc_a = (1.0 - 0.0693125 / 2.1) * sz;
  const MergedBehavior m = cb.merge(r, 2);
  EXPECT_EQ(m.k, 2);
  EXPECT_NEAR(m.s_c, sc_b, 1e-12);
  EXPECT_NEAR(m.b[Param::t_cycle], (sc_b * 3.0 + sc_a * 2.0) / (sc_b + sc_a), 1e-12);
  // step_length_x (0.05 and 0.1 in the cases) is not adaptable: the library's default.
  EXPECT_EQ(m.b[Param::step_length_x], config.behavior.defaults()[Param::step_length_x]);
  const control::Behavior def = config.behavior.defaults();
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    if (i != static_cast<int>(Param::t_cycle)) {
      EXPECT_EQ(m.b[i], def[i]) << i;
    }
  }
  // The expected performance: the same weights over the chosen evaluations' means.
  EXPECT_NEAR(m.expected[0], (sc_b * 0.2 + sc_a * 0.1) / (sc_b + sc_a), 1e-12);
  EXPECT_NEAR(m.expected[7], 120.0, 1e-9);
  // K = 1: the best case itself; K larger than the case base: all cases.
  EXPECT_EQ(cb.merge(r, 1).b[Param::t_cycle], 3.0);  // exactly the best case's value
  EXPECT_EQ(cb.merge(r, 10).k, 3);
  EXPECT_EQ(cb.merge({}, 3).k, 0);
  EXPECT_EQ(cb.merge({}, 3).b, def);
  EXPECT_THROW(cb.merge(r, 0), InputError);
}

TEST(CaseBase, RetainWithoutRebuildEqualsABuild) {
  std::vector<Experience> es;
  for (int i = 0; i < 60; ++i) {
    const double z0 = -30.0 + (i * 7 % 60), vx = 0.01 * (i % 13);
    es.push_back(makeExp(behavior(1.0 + (i % 5), 0.02 * (i % 3)),
                         {z0, 0.5 * (i % 4), 0.01 * (i % 6), 1.0 * i},
                         perf(vx, 0.05 * (i % 7), 0.2 * (i % 4), 0.1 * (i % 9))));
  }
  const CaseBase full = CaseBase::build(hexapodConfig(), es);
  CaseBase inc =
      CaseBase::build(hexapodConfig(), std::vector<Experience>(es.begin(), es.begin() + 25));
  for (std::size_t i = 25; i < es.size(); ++i) inc.retain(es[i]);
  ASSERT_EQ(inc.caseCount(), full.caseCount());
  ASSERT_EQ(inc.contextEvaluationCount(), full.contextEvaluationCount());
  EXPECT_EQ(full.caseCount(), 15u);  // 5 t_cycle x 3 step_length_x
  const CaseQuery q = pathQuery({5, 1, 0.02, 30});
  const auto a = full.rank(q), b = inc.rank(q);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].case_index, b[i].case_index);
    EXPECT_EQ(a[i].evaluation, b[i].evaluation);
    EXPECT_EQ(a[i].s_c, b[i].s_c);
    EXPECT_EQ(full.evaluation(a[i].evaluation).variances(),
              inc.evaluation(b[i].evaluation).variances());
  }
  EXPECT_EQ(full.merge(a, 3).b, inc.merge(b, 3).b);
}

TEST(CaseBase, MinEvaluationsFiltersContextEvaluationsAndCases) {
  CaseBaseOptions o;
  o.min_evaluations = 2;
  CaseBase cb(hexapodConfig(), o);
  const control::Behavior a = behavior(2.0, 0.1), b = behavior(3.0, 0.0);
  // a: twice in a far context, once in the query's; b: once.
  cb.retain(makeExp(a, {-30, 0, 0, 0}, perf(0.1, 0.1, 0.9, 0.5)));
  cb.retain(makeExp(a, {-30, 0, 0, 0}, perf(0.1, 0.1, 0.9, 0.5)));
  cb.retain(makeExp(a, {0, 0, 0, 0}, perf(0.1, 0.1, 0.9, 0.5)));
  cb.retain(makeExp(b, {0, 0, 0, 0}, perf(0.1, 0.1, 0.9, 0.5)));
  const CaseQuery q = pathQuery({0, 0, 0, 0});
  auto r = cb.rank(q);
  ASSERT_EQ(r.size(), 1u);  // b has no context evaluation with two evaluations
  EXPECT_EQ(r[0].case_index, 0);
  EXPECT_EQ(r[0].evaluation, 0);  // the far one: the near one has a single evaluation
  cb.retain(makeExp(b, {0, 0, 0, 0}, perf(0.1, 0.1, 0.9, 0.5)));
  r = cb.rank(q);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].case_index, 1);  // now usable, and in the nearer context
}

std::vector<Experience> twoControllerExperiences(bool free_gait_better) {
  // cpg: a mediocre forward walk; free_gait: one close to the command (or the reverse).
  Experience good = makeExp(behavior(3.0, 0.05), {0, 0, 0, 0}, perf(0.1, 0.3, 0.3, 0.1));
  Experience poor = makeExp(behavior(2.0, 0.2), {0, 0, 0, 0}, perf(0.35, 0.1, 2.0, 4.0));
  good.motion_controller = free_gait_better ? "free_gait" : "cpg";
  poor.motion_controller = free_gait_better ? "cpg" : "free_gait";
  Experience real = good;
  real.setup = "real";  // setups never mix
  real.b = behavior(5.0, 0.0);
  return {good, poor, real, poor};
}

TEST(CaseBasedConfigurator, TheBetterEstimateOfTwoMotionControllersWins) {
  Performance commanded;
  commanded.fill(kNaN);
  commanded[0] = 0.1;
  commanded[2] = 0.0;
  const Prioritization prio = Prioritization::preset("path_following");
  for (bool free_gait_better : {true, false}) {
    const CaseBasedConfigurator c(twoControllerConfig(), "sim",
                                  twoControllerExperiences(free_gait_better));
    const Inference inf = c.infer("walk", commanded, {0, 0, 0, 0}, prio);
    EXPECT_FALSE(inf.is_default);
    EXPECT_EQ(inf.motion_controller, free_gait_better ? "free_gait" : "cpg");
    ASSERT_EQ(inf.controllers.size(), 2u);
    EXPECT_GT(inf.s_c, std::min(inf.controllers[0].merged.s_c, inf.controllers[1].merged.s_c));
    EXPECT_EQ(inf.behavior, behavior(3.0, 0.05));  // a single usable case per controller
    EXPECT_EQ(inf.k, 1);
    EXPECT_NEAR(inf.expected[0], 0.1, 1e-12);
    EXPECT_EQ(c.caseBase("walk", "cpg")->experienceCount() +
                  c.caseBase("walk", "free_gait")->experienceCount(),
              3);  // the "real" one is not in the sim case bases
  }
}

TEST(CaseBasedConfigurator, FromALibraryFileRetainAndDefaults) {
  TempDir dir;
  const LibraryConfig config = twoControllerConfig();
  BehaviorLibrary lib = BehaviorLibrary::create(dir.file("two.ebba"), config);
  Performance commanded;
  commanded.fill(kNaN);
  commanded[0] = 0.1;
  const Prioritization prio = Prioritization::preset("path_following");
  {
    // No experience: the library's defaults, and it says so.
    const auto c = CaseBasedConfigurator::fromLibrary(lib, "sim");
    const Inference inf = c.infer("walk", commanded, {0, 0, 0, 0}, prio);
    EXPECT_TRUE(inf.is_default);
    EXPECT_EQ(inf.behavior, config.behavior.defaults());
    EXPECT_NE(inf.note.find("default"), std::string::npos);
    EXPECT_THROW(c.infer("run", commanded, {0, 0, 0, 0}, prio), InputError);
  }
  EXPECT_THROW(CaseBasedConfigurator::fromLibrary(lib, "moon"), InputError);
  lib.storeAll(twoControllerExperiences(true));
  auto c = CaseBasedConfigurator::fromLibrary(lib, "sim");
  EXPECT_EQ(c.caseBase("walk", "free_gait")->caseCount(), 1u);
  EXPECT_EQ(c.caseBase("walk", "cpg")->experienceCount(), 2);
  EXPECT_EQ(c.infer("walk", commanded, {0, 0, 0, 0}, prio).motion_controller, "free_gait");
  // Retain: a very good cpg behavior now beats free_gait.
  Experience best = makeExp(behavior(2.5, 0.1), {0, 0, 0, 0}, perf(0.1, 0.5, 0.0, 0.0));
  EXPECT_TRUE(c.retain(best));
  Experience other_setup = best;
  other_setup.setup = "real";
  EXPECT_FALSE(c.retain(other_setup));
  const Inference inf = c.infer("walk", commanded, {0, 0, 0, 0}, prio);
  EXPECT_EQ(inf.motion_controller, "cpg");
  EXPECT_EQ(inf.k, 2);  // K = 3 but cpg has two cases
}

// MergeRule::SameGait (EBBA's refinement of eq. 5.7): of the K best cases only those of the best
// case's gait (phase_shift within the tolerance) are merged; AllGaits is eq. 5.7 over all K.
TEST(CaseBasedConfigurator, SameGaitMergesOnlyTheBestCasesGait) {
  Performance commanded;
  commanded.fill(kNaN);
  commanded[0] = 0.1;
  commanded[2] = 0.0;
  const Prioritization prio = Prioritization::preset("path_following");
  const auto gait = [](double phase_shift, double t_cycle) {
    control::Behavior b = behavior(t_cycle, 0.1);
    b[Param::phase_shift] = phase_shift;
    return b;
  };
  // A tripod that tracks best, a wave gait nearly as good, and a second tripod.
  const std::vector<Experience> es = {
      makeExp(gait(0.0, 2.0), {0, 0, 0, 0}, perf(0.100, 0.3, 1.0, 1.0)),
      makeExp(gait(1.0, 4.0), {0, 0, 0, 0}, perf(0.098, 0.3, 1.0, 1.0)),
      makeExp(gait(0.05, 3.0), {0, 0, 0, 0}, perf(0.095, 0.3, 1.0, 1.0)),
  };
  CaseBasedConfiguratorOptions all;
  all.merge = MergeRule::AllGaits;
  const CaseBasedConfigurator eq57(hexapodConfig(), "sim", es, all);
  const Inference a = eq57.infer("walk", commanded, {0, 0, 0, 0}, prio);
  ASSERT_EQ(a.k, 3);
  EXPECT_EQ(a.other_gaits, 0);
  // The ranking the test relies on: the tripod, the wave gait, the second tripod.
  const auto ranking = eq57.rank("walk", commanded, {0, 0, 0, 0}, prio).front().ranking;
  ASSERT_EQ(ranking.size(), 3u);
  const CaseBase& cb = *eq57.caseBase("walk", "cpg");
  EXPECT_EQ(cb.at(ranking[0].case_index).b[Param::phase_shift], 0.0);
  EXPECT_EQ(cb.at(ranking[1].case_index).b[Param::phase_shift], 1.0);
  EXPECT_GT(a.behavior[Param::phase_shift], 0.3);  // an in-between gait nobody walked

  const CaseBasedConfigurator same(hexapodConfig(), "sim", es);  // the default rule
  EXPECT_EQ(same.options().merge, MergeRule::SameGait);
  const Inference g = same.infer("walk", commanded, {0, 0, 0, 0}, prio);
  EXPECT_EQ(g.k, 2);
  EXPECT_EQ(g.other_gaits, 1);
  const double w0 = ranking[0].s_c, w2 = ranking[2].s_c;
  EXPECT_NEAR(g.behavior[Param::phase_shift], w2 * 0.05 / (w0 + w2), 1e-12);
  EXPECT_NEAR(g.behavior[Param::t_cycle], (w0 * 2.0 + w2 * 3.0) / (w0 + w2), 1e-12);
  EXPECT_NE(g.note.find("1 better case(s) of other gaits left out"), std::string::npos);
  // A tolerance of 0: the best case alone.
  CaseBasedConfiguratorOptions exact;
  exact.gait_tolerance = 0.0;
  const Inference e = CaseBasedConfigurator(hexapodConfig(), "sim", es, exact)
                          .infer("walk", commanded, {0, 0, 0, 0}, prio);
  EXPECT_EQ(e.k, 1);
  EXPECT_EQ(e.behavior, gait(0.0, 2.0));
  EXPECT_EQ(e.other_gaits, 2);

  for (double bad : {-0.1, 1.5, kNaN}) {
    CaseBasedConfiguratorOptions o;
    o.gait_tolerance = bad;
    EXPECT_THROW(CaseBasedConfigurator(hexapodConfig(), "sim", es, o), InputError) << bad;
  }
  EXPECT_EQ(parseMergeRule("all", "--merge"), MergeRule::AllGaits);
  EXPECT_EQ(parseMergeRule(toString(MergeRule::SameGait), "--merge"), MergeRule::SameGait);
  try {
    parseMergeRule("tripod", "run: --merge");
    ADD_FAILURE() << "no error";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("run: --merge: unknown merge rule 'tripod'"),
              std::string::npos)
        << err.what();
  }
}

TEST(Prioritization, PresetsFollowTheThesis) {
  const Prioritization p = Prioritization::preset("path_following");
  const Performance table52 = {0.8, 0.2, 1.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.1, 0.1};
  EXPECT_EQ(p.w, table52);
  EXPECT_EQ(p.w_z, (Context{1, 1, 1, 1}));
  EXPECT_EQ(Prioritization::preset("efficiency").w[8], 1.0);  // w_epd 0.1 -> 1.0
  EXPECT_EQ(Prioritization::preset("efficiency").w[0], 0.8);
  EXPECT_EQ(Prioritization::preset("stability").w[5], 1.0);  // w_ssm
  EXPECT_EQ(Prioritization::preset("vibration").w[9], 1.0);
  EXPECT_EQ(Prioritization::preset("accuracy").w[5] + Prioritization::preset("accuracy").w[8] +
                Prioritization::preset("accuracy").w[9],
            0.0);
  // EBBA's scores preset: Table 5.2 with w_dsa and w_epd 1.0.
  const Performance scores = {0.8, 0.2, 1.0, 0.0, 0.0, 0.1, 1.0, 0.0, 1.0, 0.1};
  EXPECT_EQ(Prioritization::preset("scores").w, scores);
  for (const auto& n : Prioritization::presetNames()) {
    EXPECT_NO_THROW(Prioritization::preset(n).validate()) << n;
  }
  EXPECT_THROW(Prioritization::preset("fastest"), InputError);
  EXPECT_THROW(Prioritization::presetOrFile("no_such_preset_or_file.yaml"), InputError);
}

TEST(Prioritization, YamlFilesAreStrict) {
  TempDir dir;
  const auto write = [&](const std::string& text) {
    const std::string f = dir.file("prio.yaml");
    std::ofstream(f) << text;
    return f;
  };
  const Prioritization p =
      Prioritization::presetOrFile(write("base: path_following\npower: 0.5\nssm: 0\n"
                                         "context: {roughness: 2}\n"));
  EXPECT_EQ(p.w[7], 0.5);
  EXPECT_EQ(p.w[5], 0.0);
  EXPECT_EQ(p.w[0], 0.8);  // from the base
  EXPECT_EQ(p.w_z, (Context{1, 1, 1, 2}));
  const Prioritization q = Prioritization::loadFile(write("velocity_x: 1\n"));
  EXPECT_EQ(q.w[0], 1.0);
  EXPECT_EQ(q.w[2], 0.0);  // no base: unlisted weights are 0
  for (const char* bad :
       {"velocity_z: 1\n", "velocity_x: -1\n", "velocity_x: fast\n", "velocity_x: .nan\n",
        "velocity_x: 0\n", "base: quick\n", "velocity_x: 1\ncontext: {slope_z: 1}\n",
        "velocity_x: 1\ncontext: {slope_x: 0, slope_y: 0, obstacle_height: 0, "
        "roughness: 0}\n",
        "velocity_x: [1, 2]\n", "- velocity_x\n"}) {
    const std::string f = write(bad);
    try {
      Prioritization::loadFile(f);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), f) << bad;
    }
  }
}

}  // namespace
}  // namespace ebba::adaptation
