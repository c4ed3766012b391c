// Sensed perception in the Station (thesis 3.5): the state context from the robot's own range
// sensors and stance feet through the multi-level surface map, against the simulator's ground
// truth of the same regions; its determinism; `ebba perception eval` and the --perception
// options as a user runs them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "app/station/station.h"
#include "cli_run.h"
#include "core/resources.h"

using namespace ebba;
using namespace ebba::app;
namespace fs = std::filesystem;

namespace {

StationOptions sensed(PerceptionPose pose = PerceptionPose::Truth, uint64_t seed = 1) {
  StationOptions o;
  o.sim.seed = seed;
  o.evaluation.perception = Perception::Sensed;
  o.evaluation.perception_pose = pose;
  o.evaluation.compare_ground_truth = true;
  return o;
}

// Stands the hexapod at (x, 0) on drc for a full sweep of its tilting laser (4 s).
std::unique_ptr<Station> standOnDrc(double x, const StationOptions& o) {
  auto st = std::make_unique<Station>(loadScenario("hexapod", "drc"), o);
  st->simulation().placeRobot(x, 0.0, 0.0);
  st->run(4.5);
  return st;
}

std::string shortTrack() {
  const fs::path p = fs::temp_directory_path() / "ebba_perception_short.yaml";
  std::ofstream(p) << "name: short\nstart: {x: 0, y: 0, yaw_deg: 0}\n"
                   << "bounds: {x: [-2, 4], y: [-2, 2]}\npath: [[0, 0], [1.2, 0]]\n"
                   << "elements:\n"
                   << "  - {type: ramp, start: [0.6, -1], angle_deg: 8, length: 2, width: 2}\n";
  return p.string();
}

}  // namespace

TEST(SensedContext, OnTheRampTheMapGivesTheSlopeOfGroundTruth) {
  const auto st = standOnDrc(2.1, sensed());  // on the 15 deg ramp
  const auto z = st->evaluation().liveContext();
  const auto truth = st->evaluation().groundTruthContext();
  EXPECT_NEAR(truth.slope_x, 15.0, 1.5);
  EXPECT_NEAR(z.slope_x, truth.slope_x, 2.0);
  EXPECT_NEAR(z.slope_y, truth.slope_y, 2.0);
  EXPECT_GT(st->evaluation().scansInserted(), 40);
  EXPECT_GT(st->evaluation().surfaceMap().cellCount(), 1000u);
}

TEST(SensedContext, TheStepAheadIsSeenByTheLaser) {
  const auto st = standOnDrc(4.6, sensed());  // the 0.1 m step at x = 5 lies ahead
  EXPECT_NEAR(st->evaluation().contextAhead().obstacle_height, 0.1, 0.03);
  // The map holds the step's top where the laser saw it, 0.1 m above the ground around.
  const auto& map = st->evaluation().surfaceMap();
  const auto* top = map.patches(map.cellOf(5.3, 0.0));
  ASSERT_NE(top, nullptr);
  EXPECT_NEAR(top->back().height, 0.1, 0.02);  // drc's ground is at z = 0
}

TEST(SensedContext, SameSeedSameMapAnotherSeedAnotherNoise) {
  auto fingerprint = [](const Station& st) {
    std::vector<double> v;
    st.evaluation().surfaceMap().forEachCell(
        [&](const adaptation::CellIndex& c, const std::vector<adaptation::SurfacePatch>& p) {
          for (const auto& s : p) v.push_back(c.i * 1e3 + c.j + s.height + 1e3 * s.spread());
        });
    std::sort(v.begin(), v.end());
    return v;
  };
  const auto a = standOnDrc(1.0, sensed(PerceptionPose::Truth, 7));
  const auto b = standOnDrc(1.0, sensed(PerceptionPose::Truth, 7));
  const auto c = standOnDrc(1.0, sensed(PerceptionPose::Truth, 8));
  EXPECT_EQ(fingerprint(*a), fingerprint(*b));
  EXPECT_NE(fingerprint(*a), fingerprint(*c));
  const auto za = a->evaluation().liveContext().toArray();
  const auto zb = b->evaluation().liveContext().toArray();
  for (size_t i = 0; i < za.size(); ++i) {
    EXPECT_TRUE(za[i] == zb[i] || (std::isnan(za[i]) && std::isnan(zb[i]))) << i;
  }
}

TEST(SensedContext, GroundTruthPerceptionLeavesTheMapEmpty) {
  StationOptions o;
  auto st = std::make_unique<Station>(loadScenario("hexapod", "drc"), o);
  st->run(1.0);
  EXPECT_EQ(st->evaluation().surfaceMap().cellCount(), 0u);
  EXPECT_EQ(st->evaluation().scansInserted(), 0);
}

TEST(SensedContext, SnapshotsCarryTheMapAndTheRaysForTheView) {
  StationOptions o = sensed();
  o.perception_overlays = true;
  o.map_overlay_period_s = 0.0;        // a new map overlay with every snapshot
  const auto st = standOnDrc(2.1, o);  // on the 15 deg ramp
  // The laser nods from 5 to 60 deg down at 0.25 Hz; with the body pitched up the ramp's 15 deg
  // it looks over the ramp at the top of its nod. Half a nod later it looks down at the ramp.
  st->run(2.0);
  st->publishSnapshot();
  const auto snap = st->snapshot();
  ASSERT_TRUE(snap->map);
  ASSERT_TRUE(snap->rays);
  const auto& map = st->evaluation().surfaceMap();
  // The overlay is the map as it is now: every patch is drawn.
  EXPECT_EQ(snap->map->cells, map.cellCount());
  EXPECT_EQ(snap->map->patches.size(), map.patchCount());
  EXPECT_NEAR(snap->map->cell, 0.08, 1e-12);
  // Heights span the ground (z = 0) to the ramp's top at 15 deg: the colour scale.
  EXPECT_NEAR(snap->map->z_min, 0.0, 0.05);
  EXPECT_GT(snap->map->z_max, 0.3);
  for (const auto& p : snap->map->patches) {
    ASSERT_GE(p.z(), snap->map->z_min);
    ASSERT_LE(p.z(), snap->map->z_max);
  }
  // One scan per sensor, from the sensor's place on the body, each ray with its hit flag.
  ASSERT_EQ(snap->rays->scans.size(), loadScenario("hexapod", "drc").robot->range_sensors.size());
  const auto& scan = snap->rays->scans.front();
  EXPECT_EQ(scan.sensor, "head_laser");
  EXPECT_EQ(scan.ends.size(), scan.hit.size());
  EXPECT_GT(scan.ends.size(), 600u);  // 240 deg at 0.352 deg
  const auto base = st->status().base.position;
  EXPECT_LT((scan.origin.cast<double>() - base).norm(), 0.4);
  size_t hits = 0;
  for (size_t i = 0; i < scan.ends.size(); ++i) {
    ASSERT_LE((scan.ends[i] - scan.origin).norm(), 4.0f * 1.05f + 0.05f) << i;
    hits += scan.hit[i];
  }
  EXPECT_GT(hits, scan.ends.size() / 4);
}

TEST(SensedContext, TheViewsOverlaysChangeNothingOfTheRun) {
  StationOptions with = sensed();
  with.perception_overlays = true;
  const auto a = standOnDrc(1.0, with);
  const auto b = standOnDrc(1.0, sensed());
  EXPECT_EQ(a->simulation().stateHash(), b->simulation().stateHash());
  EXPECT_EQ(a->evaluation().pointsInserted(), b->evaluation().pointsInserted());
  // Without the option (the CLI) nothing is copied for a view.
  b->publishSnapshot();
  EXPECT_FALSE(b->snapshot()->map);
  EXPECT_FALSE(b->snapshot()->rays);
}

TEST(CliPerception, EvalPrintsTheErrorsAgainstGroundTruth) {
  const CliResult r =
      runCli("perception eval --robot hexapod --track " + shortTrack() + " --seed 3 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"slope_x_mae_deg", "slope_y_mae_deg", "obstacle_height_mae_m",
                          "roughness_mae", "map_update_us_per_scan", "points_per_s"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    ASSERT_TRUE(j[key].is_number()) << key << ": " << j[key];
  }
  EXPECT_TRUE(j["completed"].get<bool>());
  EXPECT_LT(j["slope_x_mae_deg"].get<double>(), 2.0);
  EXPECT_LT(j["slope_y_mae_deg"].get<double>(), 2.0);
  EXPECT_LT(j["obstacle_height_mae_m"].get<double>(), 0.03);
  EXPECT_GT(j["coverage"].get<double>(), 0.9);
  EXPECT_GT(j["points_per_s"].get<double>(), 1000.0);
}

TEST(CliPerception, OdometryPoseDriftsButStaysUseful) {
  const CliResult r = runCli("perception eval --robot hexapod --track " + shortTrack() +
                                 " --seed 3 --perception-pose odometry --json",
                             false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["perception_pose"], "odometry");
  EXPECT_GT(j["odometry_drift_m"].get<double>(), 0.0);  // the estimate is not the truth ...
  EXPECT_LT(j["odometry_drift_m"].get<double>(), 0.2);  // ... but close to it over 1.2 m
  EXPECT_LT(j["slope_x_mae_deg"].get<double>(), 3.0);
}

TEST(CliPerception, EvalWalksWithTheBehaviorAskedForAndCountsSlip) {
  const std::string climb = ebba::resourceRoot() + "/behaviors/hexapod_climb.yaml";
  const CliResult r = runCli("perception eval --robot hexapod --track " + shortTrack() +
                                 " --seed 3 --behavior " + climb + " --json",
                             false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["behavior"], climb);
  EXPECT_TRUE(j["completed"].get<bool>());
  ASSERT_TRUE(j["odometry_feet_rejected"].is_number_integer());
  ASSERT_TRUE(j["odometry_slip_periods"].is_number_integer());
  EXPECT_GE(j["odometry_slip_periods"].get<long long>(), 0);
  // Another behavior is another walk.
  const CliResult d =
      runCli("perception eval --robot hexapod --track " + shortTrack() + " --seed 3 --json", false);
  ASSERT_EQ(d.status, 0) << d.out;
  EXPECT_NE(nlohmann::json::parse(d.out)["sim_time_s"], j["sim_time_s"]);
  const CliResult bad = runCli("perception eval --robot hexapod --track flat --behavior " +
                               (fs::temp_directory_path() / "no_such_behavior.yaml").string());
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("no_such_behavior.yaml"), std::string::npos) << bad.out;
}

TEST(CliScan, WritesOneRowPerRayAndASummaryTheSameForTheSameSeed) {
  const fs::path csv = fs::temp_directory_path() / "ebba_cli_scan.csv";
  auto scan = [&](int seed) {
    const CliResult r = runCli("scan --robot hexapod --track drc --time 0.5 --for 0.3 --seed " +
                                   std::to_string(seed) + " --out " + csv.string(),
                               false);
    EXPECT_EQ(r.status, 0) << r.out;
    std::ifstream in(csv);
    std::stringstream text;
    text << in.rdbuf();
    return std::make_pair(nlohmann::json::parse(r.out), text.str());
  };
  const auto [j, text] = scan(5);
  ASSERT_EQ(j["sensors"].size(), 1u);
  const auto& laser = j["sensors"][0];
  EXPECT_EQ(laser["sensor"], "head_laser");
  // 10 Hz over 0.3 s after the first scan: 4 scans of one line each.
  EXPECT_EQ(laser["scans"].get<int>(), 4);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "x,y,z,sensor,hit,range_m,time_s");
  long long rows = 0, hits = 0;
  while (std::getline(lines, line)) {
    ++rows;
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 7u) << line;
    EXPECT_EQ(f[3], "head_laser");
    hits += f[4] == "1";
    const double range = std::stod(f[5]);
    ASSERT_GT(range, 0.0) << line;
    ASSERT_LE(range, 4.0 + 1e-9) << line;
  }
  EXPECT_EQ(rows, laser["rays"].get<long long>());
  EXPECT_EQ(hits, laser["hits"].get<long long>());
  EXPECT_GT(hits, rows / 4);
  // Scanning only reads the world: the same seed gives the same points and state.
  const auto [again, text2] = scan(5);
  EXPECT_EQ(again["state_hash"], j["state_hash"]);
  EXPECT_EQ(text2, text);
  const auto [other, text3] = scan(6);
  EXPECT_NE(text3, text);  // another seed, other noise
}

TEST(CliScan, AnUnknownSensorIsNamedWithTheRobotsSensors) {
  const CliResult r = runCli("scan --robot quadruped --track flat --sensor lidar --out " +
                             (fs::temp_directory_path() / "ebba_cli_scan_bad.csv").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no range sensor 'lidar' on quadruped (head_tof)"), std::string::npos)
      << r.out;
}

TEST(CliPerception, BadPerceptionOptionsAreRefusedByName) {
  CliResult r = runCli("walk --robot hexapod --track flat --follow-path --perception bogus");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--perception must be sensed or ground-truth"), std::string::npos) << r.out;
  r = runCli("run --robot hexapod --track flat --library x.ebba --perception-pose odometry");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("add --perception sensed"), std::string::npos) << r.out;
  r = runCli("perception eval --robot hexapod --track flat --perception-pose gps");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--perception-pose must be truth or odometry"), std::string::npos) << r.out;
  r = runCli("perception --robot hexapod");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("the subcommand is eval"), std::string::npos) << r.out;
}

TEST(CliPerception, ARobotWithoutRangeSensorsCannotSense) {
  // A copy of the hexapod without its laser.
  const fs::path dir = fs::temp_directory_path() / "ebba_blind_hexapod";
  fs::remove_all(dir);
  fs::copy(std::string(EBBA_TEST_DATA_DIR) + "/../../../resources/robots/hexapod", dir,
           fs::copy_options::recursive);
  std::stringstream text;
  text << std::ifstream(dir / "robot.yaml").rdbuf();
  const std::string yaml =
      std::regex_replace(text.str(), std::regex("\n  range:[^\n]*(\n    [^\n]*)*"), "");
  ASSERT_NE(yaml, text.str());
  std::ofstream(dir / "robot.yaml") << yaml;
  const CliResult ok =
      runCli("walk --robot " + dir.string() + " --track flat --follow-path --duration 0.5");
  ASSERT_EQ(ok.status, 0) << ok.out;  // the copy itself is fine
  const CliResult r = runCli("walk --robot " + dir.string() +
                             " --track flat --follow-path --duration 0.5 --perception sensed");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("robot.yaml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no range sensors"), std::string::npos) << r.out;
}
