// CMA-ES and PSO behind the ask/tell interface: test functions, budgets, bounds, stop reasons.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "adaptation/cmaes.h"
#include "adaptation/pso.h"

namespace ebba::adaptation {
namespace {

double sphere(const Eigen::VectorXd& x) {
  return x.squaredNorm();
}
double rosenbrock(const Eigen::VectorXd& x) {
  double f = 0;
  for (int i = 0; i + 1 < x.size(); ++i)
    f += 100 * std::pow(x(i + 1) - x(i) * x(i), 2) + std::pow(1 - x(i), 2);
  return f;
}
double rastrigin(const Eigen::VectorXd& x) {
  return 10.0 * x.size() + (x.array().square() - 10.0 * (2 * M_PI * x.array()).cos()).sum();
}

// Evaluations CMA-ES needs to reach f <= target from x0 with sigma0; -1 if it stopped first.
long long cmaesEvaluations(double (*f)(const Eigen::VectorXd&), const Eigen::VectorXd& x0,
                           double sigma0, double target, std::uint64_t seed, int lambda = 0) {
  CmaesOptions o;
  o.x0 = x0;
  o.sigma0 = sigma0;
  o.seed = seed;
  o.population = lambda;
  OptimizerBudget b;
  b.target = target;
  b.max_evaluations = 2000000;
  Cmaes es(static_cast<int>(x0.size()), o, Box(), b);
  es.minimize(f);
  return es.stopReason() == StopReason::TargetReached ? es.evaluations() : -1;
}

long long median(std::vector<long long> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Published reference: pycma's documented run of the 8-D Rosenbrock function from x0 = 0 with
// sigma0 = 0.5 and default lambda = 10 reaches f = 1.3e-11 after 4000 evaluations (f 2.4e-4
// after 3000). Tolerance: a factor of 1.5 either way on the median over 7 seeds.
TEST(Cmaes, RosenbrockMatchesPublishedEvaluationCount) {
  std::vector<long long> evals;
  for (std::uint64_t s = 1; s <= 7; ++s)
    evals.push_back(cmaesEvaluations(rosenbrock, Eigen::VectorXd::Zero(8), 0.5, 1e-10, s));
  const long long med = median(evals);
  EXPECT_GT(med, 4000 / 1.5);
  EXPECT_LT(med, 4000 * 1.5);
}

// Sphere in 10-D from x0 = 1, sigma0 = 1 (default lambda = 10) to f = 1e-10: CMA-ES converges
// linearly, ~ 1400-1600 evaluations in Hansen's tutorial runs; tolerance a factor of 1.5.
TEST(Cmaes, SphereMatchesPublishedEvaluationCount) {
  std::vector<long long> evals;
  for (std::uint64_t s = 1; s <= 7; ++s)
    evals.push_back(cmaesEvaluations(sphere, Eigen::VectorXd::Ones(10), 1.0, 1e-10, s));
  const long long med = median(evals);
  EXPECT_GT(med, 1500 / 1.5);
  EXPECT_LT(med, 1500 * 1.5);
}

// Rastrigin in 10-D needs a large population: Hansen and Kern (2004) show the success rate of
// plain CMA-ES rising with lambda to ~1 at several hundred offspring (start [1, 5]^n, sigma0 =
// 2). Measured here: lambda 100: 3/10, 400: 8/10, 800: 10/10 at ~5e4 evaluations.
TEST(Cmaes, RastriginWithLargePopulationFindsTheGlobalOptimum) {
  int success = 0;
  std::vector<long long> evals;
  for (std::uint64_t s = 1; s <= 5; ++s) {
    const long long e =
        cmaesEvaluations(rastrigin, Eigen::VectorXd::Constant(10, 3.0), 2.0, 1e-8, s, 800);
    if (e > 0) ++success, evals.push_back(e);
  }
  EXPECT_GE(success, 4);
  ASSERT_FALSE(evals.empty());
  EXPECT_GT(median(evals), 2.5e4);
  EXPECT_LT(median(evals), 1e5);
}

TEST(Cmaes, StopsOnTolFunWhenConverged) {
  CmaesOptions o;
  o.x0 = Eigen::VectorXd::Constant(4, 2.0);
  Cmaes es(4, o);
  EXPECT_NE(es.minimize(sphere), StopReason::None);
  EXPECT_TRUE(es.stopReason() == StopReason::TolFun || es.stopReason() == StopReason::TolX);
  EXPECT_LT(es.bestCost(), 1e-10);
}

TEST(Cmaes, RespectsBoxAndFindsOptimumOnTheBound) {
  Box box{Eigen::VectorXd::Constant(3, 1.0), Eigen::VectorXd::Constant(3, 4.0)};
  CmaesOptions o;
  o.seed = 4;
  OptimizerBudget b;
  b.max_evaluations = 3000;
  Cmaes es(3, o, box, b);
  bool inside = true;
  while (!es.done()) {
    const auto& xs = es.ask();
    std::vector<double> f;
    for (const auto& x : xs) {
      inside = inside && box.contains(x);
      f.push_back(sphere(x));
    }
    es.tell(f);
  }
  EXPECT_TRUE(inside);
  EXPECT_NEAR(es.bestCost(), 3.0, 1e-6);  // optimum of the box: (1, 1, 1)
}

template <typename Opt>
void expectBudgets(Opt make) {
  OptimizerBudget evals;
  evals.max_evaluations = 500;
  auto a = make(evals);
  EXPECT_EQ(a.minimize(rastrigin), StopReason::MaxEvaluations);
  EXPECT_GE(a.evaluations(), 500);
  EXPECT_LT(a.evaluations(), 500 + 100);
  OptimizerBudget clock;
  clock.max_seconds = 0.05;
  auto b = make(clock);
  EXPECT_EQ(b.minimize([](const Eigen::VectorXd& x) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    return rastrigin(x);
  }),
            StopReason::WallClock);
  OptimizerBudget target;
  target.target = 50.0;
  auto c = make(target);
  EXPECT_EQ(c.minimize(rastrigin), StopReason::TargetReached);
  EXPECT_LE(c.bestCost(), 50.0);
}

TEST(Cmaes, StopsOnEvaluationBudgetWallClockAndTarget) {
  expectBudgets([](const OptimizerBudget& b) {
    CmaesOptions o;
    o.x0 = Eigen::VectorXd::Constant(5, 3.0);
    return Cmaes(5, o, Box(), b);
  });
}

TEST(Pso, StopsOnEvaluationBudgetWallClockAndTarget) {
  expectBudgets([](const OptimizerBudget& b) {
    Box box{Eigen::VectorXd::Constant(5, -5.12), Eigen::VectorXd::Constant(5, 5.12)};
    return Pso(5, PsoOptions(), box, b);
  });
}

TEST(Pso, MinimizesSphereAndRastriginInABox) {
  Box box{Eigen::VectorXd::Constant(5, -5.12), Eigen::VectorXd::Constant(5, 5.12)};
  OptimizerBudget b;
  b.max_evaluations = 20000;
  Pso p(5, PsoOptions(), box, b);
  p.minimize(sphere);
  EXPECT_LT(p.bestCost(), 1e-8);
  int solved = 0;
  for (std::uint64_t s = 1; s <= 5; ++s) {
    PsoOptions o;
    o.seed = s;
    o.particles = 40;
    Box box2{Eigen::VectorXd::Constant(2, -5.12), Eigen::VectorXd::Constant(2, 5.12)};
    Pso q(2, o, box2, b);
    q.minimize(rastrigin);
    if (q.bestCost() < 1e-6) ++solved;
    EXPECT_TRUE(box2.contains(q.best()));
  }
  EXPECT_GE(solved, 4);
}

TEST(Pso, StallStopsWithTolFun) {
  PsoOptions o;
  o.stall_iterations = 30;
  Box box{Eigen::VectorXd::Constant(2, -1), Eigen::VectorXd::Constant(2, 1)};
  Pso p(2, o, box);
  EXPECT_EQ(p.minimize([](const Eigen::VectorXd&) { return 1.0; }), StopReason::TolFun);
}

TEST(Optimizers, AreDeterministicGivenTheSeed) {
  CmaesOptions o;
  o.x0 = Eigen::VectorXd::Constant(4, 1.0);
  o.seed = 9;
  OptimizerBudget b;
  b.max_evaluations = 400;
  Cmaes a(4, o, Box(), b), c(4, o, Box(), b);
  a.minimize(rosenbrock);
  c.minimize(rosenbrock);
  EXPECT_EQ(a.best(), c.best());
}

}  // namespace
}  // namespace ebba::adaptation
