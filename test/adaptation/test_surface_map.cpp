// The multi-level surface map and its traversable-surface filter (thesis 3.5) on synthetic point
// clouds whose surfaces are known by construction: flat ground with noise, a bridge over the
// ground, a wall, a step, a ramp, ageing, stray returns, bad options.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>

#include "adaptation/state_context.h"
#include "adaptation/surface_map.h"

namespace ebba::adaptation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Points on z = h(x, y) over [x0, x1] x [y0, y1], `per_cell` per 8 cm cell on average, with
// Gaussian height noise sigma (seeded).
void scatter(SurfaceMap& map, const std::function<double(double, double)>& h, double x0, double x1,
             double y0, double y1, int per_cell, double sigma, uint64_t seed, double t = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  std::normal_distribution<double> noise(0.0, 1.0);
  const long long n = std::llround((x1 - x0) * (y1 - y0) / (0.08 * 0.08) * per_cell);
  for (long long k = 0; k < n; ++k) {
    const double x = ux(rng), y = uy(rng);
    const double e = sigma > 0 ? sigma * noise(rng) : 0.0;
    map.insert({x, y, h(x, y) + e}, sigma * sigma, t);
  }
}

TEST(SurfaceMap, FlatNoisyGroundIsOneLevelPerCellAtTheMeanHeight) {
  SurfaceMap map;
  scatter(
      map, [](double, double) { return 0.25; }, -1, 1, -1, 1, 40, 0.01, 1);
  EXPECT_EQ(map.cellCount(), 26u * 26u);         // cells -13 .. 12 on each axis (floor(x / 8 cm))
  EXPECT_EQ(map.patchCount(), map.cellCount());  // no cell split by noise
  double worst = 0.0;
  int interior = 0;
  map.forEachCell([&](const CellIndex&, const std::vector<SurfacePatch>& cell) {
    ASSERT_EQ(cell.size(), 1u);
    EXPECT_LT(cell[0].depth, 0.06);   // the noise band, not a structure
    if (cell[0].points < 30) return;  // a cell cut by the scattered square's edge
    ++interior;
    worst = std::max(worst, std::abs(cell[0].height - 0.25));
    EXPECT_NEAR(std::sqrt(cell[0].spread()), 0.01, 0.004);
  });
  EXPECT_GT(interior, 500);
  // At least 30 points of 1 cm noise: the mean within 5 standard errors (0.9 cm).
  EXPECT_LT(worst, 0.009);
  EXPECT_EQ(map.rejected(), 0);
}

TEST(SurfaceMap, ABridgeKeepsItsDeckAndTheGroundBelow) {
  SurfaceMap map;
  // Ground at 0 everywhere; a deck at 0.5 m (5 cm thick, its edge seen from the side) over
  // x in [0, 1].
  scatter(
      map, [](double, double) { return 0.0; }, -1, 2, -0.4, 0.4, 20, 0.005, 2);
  scatter(
      map, [](double, double) { return 0.5; }, 0, 1, -0.4, 0.4, 20, 0.005, 3);
  scatter(
      map, [](double x, double) { return 0.45 + 0.05 * (x - 0.0) / 0.02; }, 0, 0.02, -0.4, 0.4, 10,
      0.0, 4);
  const auto* under = map.patches(map.cellOf(0.5, 0.0));
  ASSERT_NE(under, nullptr);
  ASSERT_EQ(under->size(), 2u);
  EXPECT_NEAR((*under)[0].height, 0.0, 0.005);
  EXPECT_NEAR((*under)[1].height, 0.5, 0.005);
  const auto* edge = map.patches(map.cellOf(0.01, 0.0));
  ASSERT_NE(edge, nullptr);
  ASSERT_EQ(edge->size(), 2u);
  EXPECT_NEAR((*edge)[1].depth, 0.05, 0.01);  // the deck's edge

  // From the ground the robot walks under the deck (0.45 m of clearance for a 0.3 m robot) ...
  TraversableOptions t;
  t.robot_height = 0.3;
  const ElevationGrid below = map.sampleTraversable({-0.5, 0, 0}, {0.5, 0}, 0.0, 0.8, 0.4, 0.08, t);
  for (double h : below.heights) EXPECT_NEAR(h, 0.0, 0.01);
  // ... and on the deck the ground 0.5 m below is not its surface.
  const ElevationGrid on = map.sampleTraversable({0.3, 0, 0.5}, {0.6, 0}, 0.0, 0.6, 0.4, 0.08, t);
  for (double h : on.heights) EXPECT_NEAR(h, 0.5, 0.01);
  // A robot taller than the clearance cannot go under: the deck is out of step reach, so the
  // cells under it are not traversable at all.
  t.robot_height = 0.55;
  const ElevationGrid tall = map.sampleTraversable({-0.5, 0, 0}, {0.5, 0}, 0.0, 0.8, 0.4, 0.08, t);
  for (double h : tall.heights) EXPECT_TRUE(std::isnan(h)) << h;
}

TEST(SurfaceMap, AWallIsOneTallPatchOutOfStepReach) {
  SurfaceMap map;
  scatter(
      map, [](double, double) { return 0.0; }, -1, 0.5, -0.4, 0.4, 20, 0.005, 5);
  // The wall's face at x = 0.52, seen from the robot's side: points from 0 to 0.6 m.
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> uz(0.0, 0.6), uy(-0.4, 0.4);
  for (int k = 0; k < 4000; ++k) map.insert({0.52, uy(rng), uz(rng)}, 1e-4, 0.0);
  const auto* face = map.patches(map.cellOf(0.52, 0.0));
  ASSERT_NE(face, nullptr);
  ASSERT_EQ(face->size(), 1u);
  EXPECT_NEAR(face->front().height, 0.6, 0.1);
  EXPECT_GT(face->front().depth, 0.45);
  TraversableOptions t;
  const ElevationGrid g = map.sampleTraversable({0, 0, 0}, {0.2, 0}, 0.0, 0.8, 0.4, 0.08, t);
  int ground = 0, unknown = 0;
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const double x = g.worldCentre(r, c).x();
      if (x < 0.48) {
        EXPECT_NEAR(g.at(r, c), 0.0, 0.01);
        ++ground;
      } else if (x > 0.48 && x < 0.56) {
        EXPECT_TRUE(std::isnan(g.at(r, c))) << "the wall's face is not traversable";
        ++unknown;
      }
    }
  }
  EXPECT_GT(ground, 0);
  EXPECT_GT(unknown, 0);
}

TEST(SurfaceMap, AStepWithinReachGivesTheObstacleHeightOfAlgorithm1) {
  SurfaceMap map;
  auto step = [](double x, double) { return x < 0.4 ? 0.0 : 0.1; };
  scatter(map, step, -0.8, 1.2, -0.5, 0.5, 30, 0.003, 7);
  TraversableOptions t;
  const ElevationGrid g = map.sampleTraversable({0, 0, 0}, {0.4, 0}, 0.0, 0.8, 0.48, 0.08, t);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const double x = g.worldCentre(r, c).x();
      if (std::abs(x - 0.4) > 0.1) {
        EXPECT_NEAR(g.at(r, c), step(x, 0), 0.01) << x;
      }
    }
  }
  ContextOptions o;
  o.obstacle_frame = ObstacleFrame::Gravity;
  const ContextValues z = estimateContext(g, o);
  EXPECT_NEAR(z.obstacle_height, 0.1, 0.01);  // by hand: one 10 cm rise ahead
  // A step beyond max_step_up is not traversable: nothing beyond it is reached.
  t.max_step_up = 0.05;
  const ElevationGrid blocked = map.sampleTraversable({0, 0, 0}, {0.4, 0}, 0.0, 0.8, 0.48, 0.08, t);
  for (int r = 0; r < blocked.rows; ++r) {
    for (int c = 0; c < blocked.cols; ++c) {
      if (blocked.worldCentre(r, c).x() > 0.5) {
        EXPECT_TRUE(std::isnan(blocked.at(r, c)));
      }
    }
  }
}

TEST(SurfaceMap, ARampSampledFromPointsGivesItsSlope) {
  SurfaceMap map;
  const double grade = std::tan(20.0 * M_PI / 180.0);
  // A 20 deg ramp rising along +x, heading 30 deg: in the heading frame it rises ahead and
  // to the right (slope_y negative), tan(slope_x) = grade cos 30, tan(slope_y) = -grade sin 30.
  scatter(
      map, [grade](double x, double) { return grade * x; }, -1.5, 1.5, -1.5, 1.5, 30, 0.005, 8);
  TraversableOptions t;
  const double yaw = 30.0 * M_PI / 180.0;
  const Eigen::Vector3d from(0, 0, 0);
  const ElevationGrid g = map.sampleTraversable(from, {0, 0}, yaw, 0.8, 0.8, 0.08, t);
  for (double h : g.heights) ASSERT_FALSE(std::isnan(h));
  const ContextValues z = estimateContext(g);
  EXPECT_NEAR(z.slope_x, std::atan(grade * std::cos(yaw)) * 180.0 / M_PI, 0.5);
  EXPECT_NEAR(z.slope_y, -std::atan(grade * std::sin(yaw)) * 180.0 / M_PI, 0.5);
  EXPECT_LT(z.roughness, 5.0);
}

TEST(SurfaceMap, StrayReturnsNeitherLiftTheSurfaceNorAddLevels) {
  SurfaceMap map;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int strays = 0;
  for (int k = 0; k < 5000; ++k) {
    double z = noise(rng);
    if (u(rng) < 0.01) {  // 1 % returns 8 cm too high (a multipath echo)
      z += 0.08;
      ++strays;
    }
    map.insert({0.04, 0.04, z}, 1e-4, 0.0);
  }
  ASSERT_GT(strays, 20);
  const auto* cell = map.patches(map.cellOf(0.04, 0.04));
  ASSERT_NE(cell, nullptr);
  ASSERT_EQ(cell->size(), 1u);
  EXPECT_NEAR(cell->front().height, 0.0, 0.005);
  EXPECT_EQ(cell->front().points, 5000);
}

TEST(SurfaceMap, AgeingForgetsWhatIsNoLongerSeenAndFollowsAChange) {
  SurfaceMapOptions o;
  o.max_age_s = 60.0;
  SurfaceMap map(o);
  map.insert({0.0, 0.0, 0.0}, 1e-4, 0.0);
  map.insert({1.0, 0.0, 0.0}, 1e-4, 50.0);
  EXPECT_EQ(map.age(100.0), 1u);  // seen at 0 s, 100 s ago
  EXPECT_EQ(map.patches(map.cellOf(0.0, 0.0)), nullptr);
  EXPECT_NE(map.patches(map.cellOf(1.0, 0.0)), nullptr);
  EXPECT_EQ(map.cellCount(), 1u);
  // A surface that moves 3 cm (within the band) is followed: with the weight capped at 64
  // points, 300 new points leave less than 1 % of the old height.
  for (int k = 0; k < 500; ++k) map.insert({1.0, 0.0, 0.0}, 1e-4, 60.0);
  for (int k = 0; k < 300; ++k) map.insert({1.0, 0.0, 0.03}, 1e-4, 61.0);
  EXPECT_NEAR(map.patches(map.cellOf(1.0, 0.0))->front().height, 0.03, 0.0003);
  // Within the keep radius of the robot nothing is forgotten, however old.
  map.insert({0.0, 0.0, 0.0}, 1e-4, 0.0);
  map.insert({2.0, 0.0, 0.0}, 1e-4, 0.0);
  EXPECT_EQ(map.age(100.0, Eigen::Vector2d(0.1, 0.0), 0.5), 1u);
  EXPECT_NE(map.patches(map.cellOf(0.0, 0.0)), nullptr);
  EXPECT_EQ(map.patches(map.cellOf(2.0, 0.0)), nullptr);
  SurfaceMapOptions never;
  never.max_age_s = 0.0;
  SurfaceMap keep(never);
  keep.insert({0.0, 0.0, 0.0}, 1e-4, 0.0);
  EXPECT_EQ(keep.age(1e9), 0u);
}

TEST(SurfaceMap, CellsAreFloorOfTheCoordinatesIncludingNegatives) {
  SurfaceMap map;
  EXPECT_EQ(map.cellOf(0.0, 0.0), (CellIndex{0, 0}));
  EXPECT_EQ(map.cellOf(-0.01, 0.079), (CellIndex{-1, 0}));
  EXPECT_EQ(map.cellOf(0.08, -0.08), (CellIndex{1, -1}));
  map.insert({-0.01, -0.01, 0.0}, 0.0, 0.0);
  map.insert({0.01, 0.01, 0.0}, 0.0, 0.0);
  EXPECT_EQ(map.cellCount(), 2u);
  EXPECT_TRUE(map.cellCentre({-1, -1}).isApprox(Eigen::Vector2d(-0.04, -0.04)));
}

TEST(SurfaceMap, BadPointsAreCountedNotStored) {
  SurfaceMap map;
  map.insert({kNaN, 0, 0}, 1e-4, 0.0);
  map.insert({0, 0, std::numeric_limits<double>::infinity()}, 1e-4, 0.0);
  map.insert({0, 0, 0}, -1.0, 0.0);
  map.insert({0, 0, 0}, kNaN, 0.0);
  EXPECT_EQ(map.rejected(), 4);
  EXPECT_EQ(map.inserted(), 0);
  EXPECT_EQ(map.cellCount(), 0u);
}

TEST(SurfaceMap, BadOptionsNameTheField) {
  auto message = [](auto make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SurfaceMapOptions o;
  o.cell = 0.0;
  EXPECT_NE(message([&] { SurfaceMap m(o); }).find("cell"), std::string::npos);
  o = {};
  o.vertical_join = 0.01;
  EXPECT_NE(message([&] { SurfaceMap m(o); }).find("vertical_join"), std::string::npos);
  o = {};
  o.max_patches = 0;
  EXPECT_NE(message([&] { SurfaceMap m(o); }).find("max_patches"), std::string::npos);
  o = {};
  o.max_age_s = kNaN;
  EXPECT_NE(message([&] { SurfaceMap m(o); }).find("max_age_s"), std::string::npos);
  SurfaceMap map;
  TraversableOptions t;
  t.robot_height = -1.0;
  EXPECT_NE(message([&] {
              map.sampleTraversable({0, 0, 0}, {0, 0}, 0, 1, 1, 0.08, t);
            }).find("robot_height"),
            std::string::npos);
  EXPECT_NE(message([&] {
              map.sampleTraversable({0, 0, 0}, {0, 0}, 0, 1, 1, 0.0, {});
            }).find("patch"),
            std::string::npos);
  EXPECT_NE(message([&] {
              map.sampleTraversable({0, 0, 0}, {0, 0}, 0, 1e6, 1e6, 0.08, {});
            }).find("too large"),
            std::string::npos);
}

TEST(SurfaceMap, AnUnseenMapGivesUnknownPatchesAndNoContext) {
  SurfaceMap map;
  const ElevationGrid g = map.sampleTraversable({0, 0, 0}, {0.5, 0}, 0.0, 0.8, 0.4, 0.08, {});
  for (double h : g.heights) EXPECT_TRUE(std::isnan(h));
  const ContextValues z = estimateContext(g);
  EXPECT_TRUE(std::isnan(z.slope_x));
}

}  // namespace
}  // namespace ebba::adaptation
