// Range sensors: exact ray casts against every terrain element type, never the robot, the noise
// and dropout statistics with a seed, determinism, the scan schedule and tilt, the shipped
// robots' sensors, and bad `sensors.range` blocks in robot.yaml.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "core/input_error.h"
#include "core/resources.h"
#include "sim/range_sensor.h"
#include "sim/simulation.h"
#include "sim/terrain.h"

#include "robot_copy_fixture.h"

using namespace ebba;
using namespace ebba::sim;
namespace fs = std::filesystem;

namespace {

const double kDeg = M_PI / 180.0;

TrackSpec inlineTrack(const std::string& elements) {
  const std::string doc =
      "name: test\nstart: {x: 0, y: 0}\nbounds: {x: [-20, 20], y: [-20, 20]}\n"
      "path: [[0, 0], [1, 0]]\nelements:\n" +
      elements;
  return loadTrack(YamlNode::loadString(doc, "inline.yaml"));
}

RangeSensorSpec laser(double fov_deg, double res_deg) {
  RangeSensorSpec s;
  s.name = "laser";
  s.kind = RangeSensorKind::Laser;
  s.fov_deg = fov_deg;
  s.resolution_deg = res_deg;
  s.rate_hz = 10.0;
  s.min_range_m = 0.05;
  s.max_range_m = 10.0;
  return s;
}

RangeSensorSpec camera(int w, int h, double fov_h, double fov_v) {
  RangeSensorSpec s;
  s.name = "tof";
  s.kind = RangeSensorKind::TofCamera;
  s.width = w;
  s.height = h;
  s.fov_h_deg = fov_h;
  s.fov_v_deg = fov_v;
  s.rate_hz = 5.0;
  s.min_range_m = 0.1;
  s.max_range_m = 10.0;
  return s;
}

Eigen::Isometry3d poseAt(const Eigen::Vector3d& p, double roll, double pitch, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = p;
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

uint64_t hashScan(const RangeScan& s) {
  uint64_t h = 1469598103934665603ULL;  // FNV-1a over the points' bytes and the hit flags
  auto add = [&h](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  };
  for (const auto& p : s.points) add(p.data(), 3 * sizeof(double));
  add(s.hit.data(), s.hit.size());
  return h;
}

std::shared_ptr<const RobotDescription> shipped(const std::string& name) {
  return std::make_shared<const RobotDescription>(loadRobotDescription(resolveRobotDir(name)));
}

std::shared_ptr<const TrackSpec> flatTrack() {
  return std::make_shared<const TrackSpec>(inlineTrack("  []\n"));
}

}  // namespace

TEST(RangeSensor, LaserFanAndCameraPixelsPointWhereTheSpecSays) {
  const RangeSensor l(laser(240.0, 0.352), 0, 0);
  ASSERT_EQ(l.directions().size(), 682u);
  const double half = 0.5 * 681 * 0.352 * kDeg;
  EXPECT_NEAR(l.directions().front().y(), -std::sin(half), 1e-12);  // right first
  EXPECT_NEAR(l.directions().back().y(), std::sin(half), 1e-12);
  EXPECT_NEAR(l.directions()[341].x(), std::cos(0.5 * 0.352 * kDeg), 1e-12);
  const RangeSensor c(camera(4, 2, 90.0, 60.0), 0, 0);
  ASSERT_EQ(c.directions().size(), 8u);
  // Top-left pixel looks left and up, bottom-right right and down; the outer pixel edges span the
  // field of view: pixel centre at 3/4 of the half width, tan = 0.75 tan(45 deg).
  const Eigen::Vector3d tl = c.directions().front(), br = c.directions().back();
  EXPECT_GT(tl.y(), 0.0);
  EXPECT_GT(tl.z(), 0.0);
  EXPECT_LT(br.y(), 0.0);
  EXPECT_LT(br.z(), 0.0);
  EXPECT_NEAR(tl.y() / tl.x(), 0.75, 1e-12);
  EXPECT_NEAR(tl.z() / tl.x(), 0.5 * std::tan(30.0 * kDeg), 1e-12);
}

TEST(RangeSensor, FlatGroundGivesPointsAtZeroWithinTheNoise) {
  World world;
  Terrain terrain(world, inlineTrack("  []\n"));
  TerrainRayCaster caster(world);
  RangeSensorSpec spec = laser(90.0, 0.5);
  spec.noise_sigma_m = 0.01;
  RangeSensor sensor(spec, 0, 3);
  // 0.3 m above the ground, pitched 30 deg down: every ray of the fan meets the ground.
  const RangeScan s = sensor.scan(caster, poseAt({1.0, 2.0, 0.3}, 0.0, 30 * kDeg, 0.4), 0.0);
  ASSERT_EQ(s.points.size(), 181u);
  EXPECT_EQ(s.hits(), s.points.size());
  double worst = 0.0;
  for (size_t i = 0; i < s.points.size(); ++i) {
    // Noise along the ray moves the point by sigma * sin(elevation) <= sigma vertically.
    worst = std::max(worst, std::fabs(s.points[i].z()));
    EXPECT_NEAR((s.points[i] - s.pose.translation()).norm(), s.range[i], 1e-5);
  }
  EXPECT_LT(worst, 5.0 * 0.01);
  EXPECT_GT(worst, 0.0);  // the noise is there
  // Without noise: exactly on the ground, at 0.3 / sin(30 deg) along the centre ray.
  spec.noise_sigma_m = 0.0;
  RangeSensor exact(spec, 0, 3);
  const RangeScan e = exact.scan(caster, poseAt({1.0, 2.0, 0.3}, 0.0, 30 * kDeg, 0.4), 0.0);
  for (const auto& p : e.points) EXPECT_NEAR(p.z(), 0.0, 1e-9);
  EXPECT_NEAR(e.range[90], 0.6, 1e-6);  // stored as float
}

TEST(RangeSensor, RangeToABoxFaceAndTopIsExact) {
  World world;
  Terrain terrain(world,
                  inlineTrack("  - {type: box, center: [2, 0, 0.25], size: [0.4, 1.0, 0.5]}\n"));
  TerrainRayCaster caster(world);
  // Horizontal rays at 0.2 m height towards the box's front face at x = 1.8.
  RangeSensor sensor(laser(20.0, 1.0), 0, 0);
  const RangeScan s = sensor.scan(caster, poseAt({0.0, 0.0, 0.2}, 0, 0, 0), 0.0);
  ASSERT_EQ(s.points.size(), 21u);
  for (size_t i = 0; i < s.points.size(); ++i) {
    const double a = (static_cast<double>(i) - 10.0) * kDeg;
    ASSERT_TRUE(s.hit[i]) << i;
    EXPECT_NEAR(s.range[i], 1.8 / std::cos(a), 1e-5) << i;  // float storage
    EXPECT_NEAR(s.points[i].x(), 1.8, 1e-5) << i;
  }
  // Straight down onto the top (0.5 m) and, beside the box, onto the ground.
  EXPECT_NEAR(*caster.cast({2.1, 0.3, 1.0}, {0, 0, -1}, 5.0), 0.5, 1e-12);
  EXPECT_NEAR(*caster.cast({2.5, 0.3, 1.0}, {0, 0, -1}, 5.0), 1.0, 1e-12);
  // Beyond max range: no return.
  EXPECT_FALSE(caster.cast({0.0, 0.0, 0.2}, {1, 0, 0}, 1.7).has_value());
  EXPECT_FALSE(caster.cast({0.0, 0.0, 0.2}, {0, 0, 1}, 100.0).has_value());  // open sky
}

TEST(RangeSensor, RampAndHeightfieldHitsLieOnTheirSurfaces) {
  World world;
  Terrain terrain(world,
                  inlineTrack("  - {type: ramp, start: [1, 0], angle_deg: 15, length: 2, "
                              "width: 1}\n"
                              "  - {type: heightfield, center: [5, 3], size: [4, 4], "
                              "resolution: 0.05, kind: hill, amplitude: 0.5, sigma: 1.0}\n"));
  TerrainRayCaster caster(world);
  // Down onto the ramp's incline: height tan(15 deg) * (x - 1).
  const double x = 1.7;
  EXPECT_NEAR(2.0 - *caster.cast({x, 0.1, 2.0}, {0, 0, -1}, 5.0), std::tan(15 * kDeg) * (x - 1),
              1e-9);
  // Slanted rays into the hill: each hit point lies on the surface the feet touch (heightAt).
  int hits = 0;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d o(2.0, 3.0 + 0.05 * i - 1.0, 1.2);
    const Eigen::Vector3d d = Eigen::Vector3d(1.0, 0.1, -0.35 - 0.01 * i).normalized();
    const auto r = caster.cast(o, d, 10.0);
    ASSERT_TRUE(r.has_value()) << i;
    const Eigen::Vector3d p = o + *r * d;
    if (p.x() > 3.05) ++hits;  // on the hill, not the ground before it
    EXPECT_NEAR(p.z(), terrain.heightAt(p.x(), p.y()), 1e-6) << i;
  }
  EXPECT_GT(hits, 20);
  // The hill's peak from above.
  EXPECT_NEAR(2.0 - *caster.cast({5.0, 3.0, 2.0}, {0, 0, -1}, 5.0), 0.5, 1e-6);
}

TEST(RangeSensor, HeightfieldCastInPiecesEqualsOdesWholeRay) {
  World world;
  Terrain terrain(world, inlineTrack("  - {type: heightfield, center: [3, 0], size: [3, 3], "
                                     "resolution: 0.02, kind: gravel, amplitude: 0.05, "
                                     "seed: 3}\n"));
  dGeomID hf = nullptr;
  for (int i = 0; i < dSpaceGetNumGeoms(world.terrainSpace()); ++i) {
    dGeomID g = dSpaceGetGeom(world.terrainSpace(), i);
    if (dGeomGetClass(g) == dHeightfieldClass) hf = g;
  }
  ASSERT_NE(hf, nullptr);
  TerrainRayCaster caster(world);
  dGeomID whole = dCreateRay(nullptr, 4.0);  // ODE's whole-ray cast is slow: few, short rays
  dGeomRaySetClosestHit(whole, 1);
  int compared = 0;
  for (int i = 0; i < 24; ++i) {  // shallow rays from 0.3 m high, 0.3 m before the field
    const Eigen::Vector3d o(1.2, -1.0 + 0.08 * i, 0.3);
    const Eigen::Vector3d d = Eigen::Vector3d(1.0, 0.02 * (i % 7), -0.1 - 0.004 * i).normalized();
    dGeomRaySet(whole, o.x(), o.y(), o.z(), d.x(), d.y(), d.z());
    dContactGeom c[64];
    const int n = dCollide(whole, hf, 64, c, sizeof(dContactGeom));
    if (n == 0) continue;
    double nearest = 1e9;
    for (int k = 0; k < n; ++k) nearest = std::min(nearest, static_cast<double>(c[k].depth));
    const auto r = caster.cast(o, d, 4.0);
    ASSERT_TRUE(r.has_value()) << i;
    EXPECT_NEAR(*r, nearest, 1e-9) << i;
    ++compared;
  }
  dGeomDestroy(whole);
  EXPECT_GT(compared, 18);
}

TEST(RangeSensor, RaysPassThroughTheRobotsOwnLinks) {
  auto desc = std::make_shared<RobotDescription>(loadRobotDescription(resolveRobotDir("hexapod")));
  // A camera at the body origin, inside the body box, looking straight down through the body's
  // bottom and between and through the legs.
  RangeSensorSpec c = camera(40, 40, 140.0, 140.0);
  c.link = desc->base_link;
  c.mount = poseAt({0, 0, 0}, 0, 90 * kDeg, 0);
  c.min_range_m = 0.0;
  desc->range_sensors = {c};
  Simulation sim(desc, flatTrack());
  sim.run(0.3);
  RangeSensors sensors(sim, 0);
  const RangeScan s = sensors.scanNow(0);
  EXPECT_EQ(s.hits(), s.points.size());
  const double h = sim.robot().groundTruth().position.z();
  EXPECT_GT(h, 0.15);
  for (const auto& p : s.points) EXPECT_NEAR(p.z(), 0.0, 1e-6);  // the ground, never a link
}

TEST(RangeSensor, NoiseMeanAndSigmaGrowWithRangeAsSpecified) {
  World world;
  Terrain terrain(world, inlineTrack("  []\n"));
  TerrainRayCaster caster(world);
  RangeSensorSpec spec = camera(100, 100, 100.0, 100.0);
  spec.noise_sigma_m = 0.01;
  spec.noise_sigma_per_m = 0.02;
  RangeSensor sensor(spec, 0, 11);
  const Eigen::Isometry3d pose = poseAt({0, 0, 1.0}, 0, 90 * kDeg, 0);  // looking down, 1 m
  double sum = 0.0, sum2 = 0.0, near_sq = 0.0, far_sq = 0.0;
  int n = 0, n_near = 0, n_far = 0;
  for (int frame = 0; frame < 3; ++frame) {
    const RangeScan s = sensor.scan(caster, pose, 0.0);
    for (size_t i = 0; i < s.points.size(); ++i) {
      ASSERT_TRUE(s.hit[i]);
      const Eigen::Vector3d d = (s.points[i] - pose.translation()).normalized();
      const double truth = 1.0 / -d.z();
      const double err = s.range[i] - truth;
      const double z = err / (0.01 + 0.02 * truth);
      sum += z;
      sum2 += z * z;
      ++n;
      if (truth < 1.1) {
        near_sq += err * err;
        ++n_near;
      } else if (truth > 1.4) {
        far_sq += err * err;
        ++n_far;
      }
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(sd, 1.0, 0.03);
  // The raw sigma at > 1.4 m exceeds the one at < 1.1 m (0.038 vs <= 0.032 m).
  ASSERT_GT(n_near, 1000);
  ASSERT_GT(n_far, 1000);
  EXPECT_GT(std::sqrt(far_sq / n_far), 1.12 * std::sqrt(near_sq / n_near));
}

TEST(RangeSensor, DropoutFractionMatchesTheProbability) {
  World world;
  Terrain terrain(world, inlineTrack("  []\n"));
  TerrainRayCaster caster(world);
  RangeSensorSpec spec = camera(100, 100, 60.0, 60.0);
  spec.dropout = 0.2;
  RangeSensor sensor(spec, 0, 5);
  const RangeScan s = sensor.scan(caster, poseAt({0, 0, 1.0}, 0, 90 * kDeg, 0), 0.0);
  const double missed = 1.0 - static_cast<double>(s.hits()) / static_cast<double>(s.hit.size());
  EXPECT_NEAR(missed, 0.2, 4.0 * std::sqrt(0.2 * 0.8 / 10000.0));
  for (size_t i = 0; i < s.hit.size(); ++i) {
    if (!s.hit[i]) {
      EXPECT_FLOAT_EQ(s.range[i], 10.0f);  // no return: the ray's end at max range
    }
  }
}

TEST(RangeSensor, MinimumRangeAndMaximumRangeGiveNoReturn) {
  World world;
  Terrain terrain(world, inlineTrack("  []\n"));
  TerrainRayCaster caster(world);
  RangeSensorSpec spec = laser(10.0, 10.0);  // two rays
  spec.min_range_m = 0.5;
  RangeSensor close(spec, 0, 0);
  EXPECT_EQ(close.scan(caster, poseAt({0, 0, 0.3}, 0, 90 * kDeg, 0), 0.0).hits(), 0u);
  EXPECT_EQ(close.scan(caster, poseAt({0, 0, 0.6}, 0, 90 * kDeg, 0), 0.0).hits(), 2u);
  spec.max_range_m = 0.55;
  RangeSensor short_range(spec, 0, 0);
  EXPECT_EQ(short_range.scan(caster, poseAt({0, 0, 0.6}, 0, 90 * kDeg, 0), 0.0).hits(), 0u);
}

TEST(RangeSensor, TiltIsATriangleWaveAndTurnsTheScan) {
  RangeSensorSpec spec = laser(10.0, 10.0);
  spec.tilt_min_deg = 10.0;
  spec.tilt_max_deg = 50.0;
  spec.tilt_rate_hz = 0.5;  // 2 s period
  const RangeSensor s(spec, 0, 0);
  EXPECT_NEAR(s.tiltAt(0.0), 10 * kDeg, 1e-12);
  EXPECT_NEAR(s.tiltAt(0.5), 30 * kDeg, 1e-12);
  EXPECT_NEAR(s.tiltAt(1.0), 50 * kDeg, 1e-12);
  EXPECT_NEAR(s.tiltAt(1.5), 30 * kDeg, 1e-12);
  EXPECT_NEAR(s.tiltAt(2.0), 10 * kDeg, 1e-12);
  // The centre direction of the scan at 1 s points 50 deg below the horizontal.
  const Eigen::Isometry3d p = s.pose(Eigen::Isometry3d::Identity(), 1.0);
  const Eigen::Vector3d x = p.linear().col(0);
  EXPECT_NEAR(std::asin(-x.z()), 50 * kDeg, 1e-12);
  RangeSensorSpec fixed = spec;
  fixed.tilt_min_deg = fixed.tilt_max_deg = fixed.tilt_rate_hz = 0.0;
  EXPECT_EQ(RangeSensor(fixed, 0, 0).tiltAt(0.7), 0.0);
}

TEST(RangeSensors, ScanAtTheirRatesAndLeaveThePhysicsUnchanged) {
  const auto robot = shipped("hexapod");
  ASSERT_EQ(robot->range_sensors.size(), 1u);
  // One after the other: ODE's quickstep draws from a process-wide generator, which each
  // Simulation reseeds, so two simulations stepped in turn would disturb each other.
  std::vector<double> times;
  uint64_t with_hash = 0;
  {
    Simulation with(robot, flatTrack(), {});
    RangeSensors sensors(with, 0);
    for (int i = 0; i < 1000; ++i) {
      ASSERT_TRUE(with.step());
      for (const RangeScan& s : sensors.poll()) times.push_back(s.time_s);
    }
    with_hash = with.stateHash();
  }
  Simulation without(robot, flatTrack(), {});
  ASSERT_TRUE(without.run(1.0));
  // 10 Hz over (0, 1] s: the scan due at 0 (taken after the first step) and at 0.1 .. 1.0.
  ASSERT_EQ(times.size(), 11u);
  EXPECT_NEAR(times[0], 0.001, 1e-9);
  for (size_t i = 1; i < times.size(); ++i) EXPECT_NEAR(times[i], 0.1 * i, 1e-9);
  EXPECT_EQ(with_hash, without.stateHash());
}

TEST(RangeSensors, DeterministicForASeedAndDifferentForAnother) {
  auto scanHash = [](const std::string& robot, uint64_t seed) {
    SimulationOptions opt;
    opt.seed = seed;
    Simulation sim(shipped(robot), flatTrack(), opt);
    RangeSensors sensors(sim, seed);
    sim.run(0.25);
    uint64_t h = 0;
    for (int k = 0; k < 3; ++k) h = h * 31 + hashScan(sensors.scanNow(0));
    return h;
  };
  for (const std::string robot : {"hexapod", "quadruped"}) {
    EXPECT_EQ(scanHash(robot, 7), scanHash(robot, 7)) << robot;
    EXPECT_NE(scanHash(robot, 7), scanHash(robot, 8)) << robot;
  }
}

TEST(RangeSensors, ShippedRobotsSeeTheGroundAhead) {
  for (const std::string name : {"hexapod", "quadruped"}) {
    const auto robot = shipped(name);
    ASSERT_EQ(robot->range_sensors.size(), 1u) << name;
    Simulation sim(robot, flatTrack(), {});
    RangeSensors sensors(sim, 1);
    sim.run(0.5);
    const RangeScan s = sensors.scanNow(0);
    const Eigen::Vector3d base = sim.robot().groundTruth().position;
    size_t ahead = 0;
    for (size_t i = 0; i < s.points.size(); ++i) {
      if (!s.hit[i]) continue;
      EXPECT_NEAR(s.points[i].z(), 0.0, 0.15) << name << " ray " << i;  // ground, within noise
      if (s.points[i].x() > base.x() + 0.3) ++ahead;
    }
    if (robot->range_sensors[0].kind == RangeSensorKind::TofCamera) {
      EXPECT_EQ(s.points.size(), 88u * 72u);
      EXPECT_GT(s.hits(), s.points.size() * 9 / 10) << name;  // all but the dropouts
      EXPECT_EQ(ahead, s.hits()) << name;                     // everything ahead of the feet
    } else {
      EXPECT_EQ(s.points.size(), 682u);
      EXPECT_GT(ahead, 100u) << name;  // the front part of the fan, nodded down onto the ground
    }
  }
}

namespace {

// The arm test robot's copy with a `sensors` block appended to its robot.yaml.
class BadRangeSensor : public RobotCopyTest {
 protected:
  void SetUp() override {
    RobotCopyTest::SetUp();
    base_ = yaml_;
    base_lines_ = static_cast<int>(std::count(base_.begin(), base_.end(), '\n'));
  }
  // The error of loading with these `sensors.range` entries ("" if it loads).
  std::string load(const std::string& entries) {
    yaml_ = base_ + "sensors:\n  range:\n" + entries;
    return RobotCopyTest::load();
  }
  // Line of the n-th (1-based) entry line in the file.
  int line(int n) const { return base_lines_ + 2 + n; }
  std::string base_;
  int base_lines_ = 0;
};

const std::string kLaser =
    "    - name: l\n"             // line 1
    "      type: laser\n"         // 2
    "      link: body\n"          // 3
    "      fov_deg: 180\n"        // 4
    "      resolution_deg: 1\n"   // 5
    "      rate_hz: 10\n"         // 6
    "      range_m: [0.1, 4]\n";  // 7

std::string with(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  if (p == std::string::npos) throw std::logic_error(from);
  return s.replace(p, from.size(), to);
}

}  // namespace

TEST_F(BadRangeSensor, AGoodBlockLoads) {
  ASSERT_EQ(load(kLaser + "      xyz: [0.1, 0, 0.2]\n      rpy: [0, 0.5, 0]\n"
                          "      tilt: {min_deg: 0, max_deg: 30, rate_hz: 1}\n"
                          "      noise_sigma_m: 0.01\n      dropout: 0.1\n"
                          "    - name: c\n      type: tof_camera\n      link: body\n"
                          "      fov_deg: [40, 30]\n      image: [16, 12]\n      rate_hz: 5\n"
                          "      range_m: [0.1, 5]\n"),
            "");
  ASSERT_EQ(desc_.range_sensors.size(), 2u);
  const RangeSensorSpec& l = desc_.range_sensors[0];
  EXPECT_EQ(l.rayCount(), 181);
  EXPECT_TRUE(l.tilting());
  EXPECT_NEAR(l.mount.translation().z(), 0.2, 1e-12);
  EXPECT_NEAR(l.mount.linear()(2, 0), -std::sin(0.5), 1e-12);  // pitched down by 0.5 rad
  EXPECT_EQ(l.line, line(1));
  EXPECT_EQ(desc_.range_sensors[1].rayCount(), 16 * 12);
  EXPECT_EQ(desc_.range_sensors[1].kind, RangeSensorKind::TofCamera);
}

TEST_F(BadRangeSensor, ErrorsNameFileLineAndField) {
  struct Case {
    std::string entries, field, reason;
    int line;
  };
  const std::vector<Case> cases = {
      {kLaser + "      colour: red\n", "sensors.range[0].colour", "unknown field", 8},
      {with(kLaser, "type: laser", "type: sonar"), "sensors.range[0].type", "sonar", 2},
      {with(kLaser, "link: body", "link: head"), "sensors.range[0].link", "no link 'head'", 3},
      {kLaser + "      image: [4, 4]\n", "sensors.range[0].image", "unknown field", 8},
      {kLaser + "      dropout: 1.5\n", "sensors.range[0].dropout", "must be in [0, 0.99]", 8},
      {kLaser + "      noise_sigma_m: -0.1\n", "sensors.range[0].noise_sigma_m", "must be in", 8},
      {with(kLaser, "range_m: [0.1, 4]", "range_m: [4, 0.1]"), "sensors.range[0].range_m",
       "0 <= min < max", 7},
      {with(kLaser, "      rate_hz: 10\n", ""), "sensors.range[0].rate_hz", "missing", 1},
      {with(kLaser, "rate_hz: 10", "rate_hz: 0"), "sensors.range[0].rate_hz", "must be in", 6},
      {with(kLaser, "resolution_deg: 1", "resolution_deg: 200"), "sensors.range[0].resolution_deg",
       "must not exceed fov_deg", 5},
      {kLaser + "      tilt: {min_deg: 30, max_deg: 10, rate_hz: 1}\n",
       "sensors.range[0].tilt.max_deg", "must be > min_deg", 8},
      {kLaser + "      tilt: {min_deg: 0, max_deg: 10}\n", "sensors.range[0].tilt.rate_hz",
       "missing", 8},
      {kLaser + "      xyz: [0, 0]\n", "sensors.range[0].xyz", "3", 8},
      {kLaser + with(kLaser, "name: l", "name: l"), "sensors.range[1].name", "a second", 8},
      {"    - name: c\n      type: tof_camera\n      link: body\n      fov_deg: [40, 200]\n"
       "      image: [16, 12]\n      rate_hz: 5\n      range_m: [0.1, 5]\n",
       "sensors.range[0].fov_deg", "(0, 170)", 4},
      {"    - name: c\n      type: tof_camera\n      link: body\n      fov_deg: [40, 30]\n"
       "      image: [16, 0]\n      rate_hz: 5\n      range_m: [0.1, 5]\n",
       "sensors.range[0].image", "[1, 4096]", 5},
      {"    - name: c\n      type: tof_camera\n      link: body\n      fov_deg: [40, 30]\n"
       "      image: [16, 12]\n      rate_hz: 5\n      range_m: [0.1, 5]\n      tilt: {}\n",
       "sensors.range[0].tilt", "unknown field", 8},
  };
  for (const Case& c : cases) {
    const std::string err = load(c.entries);
    SCOPED_TRACE(c.entries);
    EXPECT_NE(err.find((dir_ / "robot.yaml").string() + ":" + std::to_string(line(c.line)) + ":"),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("'" + c.field), std::string::npos) << err;
    EXPECT_NE(err.find(c.reason), std::string::npos) << err;
  }
}
