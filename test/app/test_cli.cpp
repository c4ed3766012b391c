// The headless CLI as a user runs it: JSON on stdout, clear errors and exit codes.
#include <gtest/gtest.h>

#include "cli_run.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/station/scenario.h"

namespace fs = std::filesystem;

namespace {

using Result = CliResult;

Result run(const std::string& args, bool with_stderr = true) {
  return runCli(args, with_stderr);
}

// The walk trace's header (`walk --trace`, `run --trace`).
const char* kTraceHeader =
    "t_s,x,y,z,roll_deg,pitch_deg,yaw_deg,vx_cmd,vrot_cmd_deg,stance_feet,belly_contact,"
    "leg_contact,tipped,falls,legs";

// A CSV file's header line (into `header`) and its rows split at commas.
std::vector<std::vector<std::string>> readCsv(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  header->clear();
  if (!std::getline(in, *header)) return rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::string tempFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

// `run --trace` writes what `walk --trace` writes, for the configurator's walk: one row per
// control period to the run's end, where the report says the robot is; a path that cannot be
// written is refused naming --trace.
TEST(Cli, RunTraceHasARowPerControlPeriodEndingWhereTheRunEnds) {
  const fs::path dir = fs::temp_directory_path() / "ebba_run_trace";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string lib = (dir / "empty.ebba").string();
  ASSERT_EQ(run("kb create --robot hexapod --library " + lib).status, 0);
  const std::string trace = (dir / "t.csv").string();
  const std::string report = (dir / "r.json").string();
  const Result r = run("run --robot hexapod --track flat --mode cbr --library " + lib +
                       " --max-time 2 --seed 1 --report " + report + " --trace " + trace);
  ASSERT_EQ(r.status, 0) << r.out;
  std::string header;
  const auto rows = readCsv(trace, &header);
  EXPECT_EQ(header, kTraceHeader);
  for (const auto& cells : rows) ASSERT_EQ(cells.size(), 15u);
  // 200 periods of 10 ms, and the final state once more.
  ASSERT_EQ(rows.size(), 201u);
  const double firstX = std::stod(rows.front()[1]);
  const std::vector<std::string>& last = rows.back();
  EXPECT_NEAR(std::stod(last[0]), 2.0, 1e-9);
  // The follower's command at its top speed: the hexapod's (robot.yaml follower: max_velocity_x),
  // not the 0.16 the command's 0.02 m/s quantization rounds it to.
  EXPECT_NEAR(std::stod(last[7]), 0.15, 1e-9);
  EXPECT_GT(std::stod(last[1]) - firstX, 0.02);  // walking along the path
  EXPECT_EQ(last[13], "0");
  const Result bad =
      run("run --robot hexapod --track flat --library " + lib + " --trace /nonexistent/dir/t.csv");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("--trace"), std::string::npos) << bad.out;
  fs::remove_all(dir);
}

TEST(Cli, SimPrintsTheDocumentedJson) {
  const Result r = run("sim --robot quadruped --track flat --duration 0.5 --seed 3", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"sim_time_s", "wall_time_s", "real_time_factor", "base_start", "base_end",
                        "max_penetration_m", "diverged"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  for (const char* k : {"x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg"}) {
    EXPECT_TRUE(j["base_end"].contains(k)) << k;
  }
  EXPECT_NEAR(j["sim_time_s"].get<double>(), 0.5, 1e-9);
  EXPECT_FALSE(j["diverged"].get<bool>());
  EXPECT_NEAR(j["base_end"]["z"].get<double>(), 0.42, 0.03);
}

TEST(Cli, SameSeedSameStateHash) {
  const Result a = run("sim --robot hexapod --track outdoor --duration 0.3 --seed 5", false);
  const Result b = run("sim --robot hexapod --track outdoor --duration 0.3 --seed 5", false);
  ASSERT_EQ(a.status, 0);
  ASSERT_EQ(b.status, 0);
  EXPECT_EQ(nlohmann::json::parse(a.out)["state_hash"], nlohmann::json::parse(b.out)["state_hash"]);
}

TEST(Cli, UnknownRobotAndTrackNames) {
  Result r = run("sim --robot octopod --track flat --duration 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("unknown robot 'octopod'"), std::string::npos) << r.out;
  r = run("sim --robot hexapod --track moon --duration 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("unknown track 'moon'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("drc"), std::string::npos) << r.out;  // lists the shipped tracks
}

TEST(Cli, RobotAndTrackByPath) {
  const std::string track = tempFile("ebba_cli_track.yaml",
                                     "name: t\nstart: {x: 0, y: 0, yaw_deg: 90}\n"
                                     "bounds: {x: [-3, 3], y: [-3, 3]}\npath: [[0, 0], [0, 2]]\n");
  const Result r = run("sim --robot " + std::string(EBBA_TEST_DATA_DIR) + "/robots/arm --track " +
                           track + " --duration 0.2",
                       false);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["robot"], "arm");
}

TEST(Cli, BadTrackFileNamesFileAndLine) {
  const std::string track = tempFile("ebba_cli_badtrack.yaml",
                                     "name: t\nstart: {x: 0, y: 0, yaw_deg: 0}\n"
                                     "bounds: {x: [-3, 3], y: [-3, 3]}\npath: [[0, 0], [2, 0]]\n"
                                     "elements:\n  - type: volcano\n    height: 3\n");
  const Result r = run("sim --robot hexapod --track " + track + " --duration 0.2");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("ebba_cli_badtrack.yaml:6"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("volcano"), std::string::npos) << r.out;
}

TEST(Cli, BadOptionsAreRejected) {
  Result r = run("sim --robot hexapod --track flat --duration soon");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--duration"), std::string::npos) << r.out;
  r = run("sim --robot hexapod --track flat --durration 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("unknown option --durration"), std::string::npos) << r.out;
  r = run("sim --track flat");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("missing option --robot"), std::string::npos) << r.out;
  r = run("frobnicate");
  EXPECT_EQ(r.status, 2);
  // Refused with exit status 2 and a message that names the option.
  const auto refused = [](const std::string& command, const std::string& message) {
    const Result res = run(command);
    EXPECT_EQ(res.status, 2) << command;
    EXPECT_NE(res.out.find(message), std::string::npos) << command << "\n" << res.out;
  };
  // The warm start: on or off, and only with the compliant velocity loop, whether the stiff
  // loop comes from the rigid setting, the robot's physics or the command line.
  refused("sim --robot hexapod --track flat --warm-start yes",
          "--warm-start must be on or off, got 'yes'");
  refused("sim --robot hexapod --track flat --physics rigid --warm-start on",
          "--warm-start on needs the compliant velocity loop, --servo-damping 30");
  refused("sim --robot quadruped --track flat --warm-start on",
          "--warm-start on needs the compliant velocity loop, --servo-damping 30");
  refused("sim --robot hexapod --track flat --servo-damping 1e6",
          "--servo-damping 1e+06 is stiffer than the warm start of the robot's physics allows");
  refused("sim --robot hexapod --track flat --physics soft",
          "sim: --physics must be robot or rigid, got 'soft'");
  r =
      run("sim --robot hexapod --track flat --duration 0.2 --physics rigid --warm-start on "
          "--servo-damping 30");
  EXPECT_EQ(r.status, 0) << r.out;
  r = run("sim --robot hexapod --track flat --duration 0.2 --servo-damping 1e6 --warm-start off");
  EXPECT_EQ(r.status, 0) << r.out;
  // The benchmarks refuse it before they measure anything, naming their own options.
  refused("bench fidelity --warm-start on",
          "--warm-start on needs the compliant velocity loop, --servo-damping 30");
  refused("bench generate --baseline-warm-start on",
          "--baseline-warm-start on needs the compliant velocity loop, "
          "--baseline-servo-damping 30");
  // The sweep order: one of two names, on every command that simulates and on the benchmarks.
  refused("sim --robot hexapod --track flat --sweep-order sideways",
          "sim: --sweep-order must be creation or trunk, got 'sideways'");
  refused("bench fidelity --sweep-order Trunk",
          "bench fidelity: --sweep-order must be creation or trunk, got 'Trunk'");
  refused("bench generate --baseline-sweep-order leaves",
          "--baseline-sweep-order must be creation or trunk, got 'leaves'");
  // The hexapod's own physics (robot.yaml) is swept from the trunk; the creation order, asked
  // for, is other physics (the rows' order changes the truncated sweeps' solution).
  r = run("sim --robot hexapod --track flat --duration 0.2");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"sweep_order\": \"trunk\""), std::string::npos) << r.out;
  const CliResult creation =
      run("sim --robot hexapod --track flat --duration 0.2 --sweep-order creation");
  EXPECT_NE(creation.out.find("\"sweep_order\": \"creation\""), std::string::npos) << creation.out;
  const auto hash = [](const std::string& out) {
    const size_t at = out.find("\"state_hash\"");
    return at == std::string::npos ? std::string() : out.substr(at, out.find('\n', at) - at);
  };
  EXPECT_FALSE(hash(r.out).empty()) << r.out;
  EXPECT_NE(hash(r.out), hash(creation.out));
}

// bench walk's bare side replays the walking controller's joint targets through the bare physics
// and must walk the same motion bit for bit, also at the hexapod's own physics, whose warm start
// carries each step's wrenches to the next (a bare loop without Robot::carryWarmStart walks
// another motion and the comparison is void); the report names each robot's physics.
TEST(Cli, BenchWalkBareSideWalksTheSameMotionAtEachRobotsPhysics) {
  const Result r = run("bench walk --reps 1 --seconds 0.3 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto rows = nlohmann::json::parse(r.out.substr(r.out.find('[')));
  ASSERT_EQ(rows.size(), 2u) << r.out;
  for (const auto& row : rows) EXPECT_TRUE(row["same_motion"].get<bool>()) << row.dump();
  EXPECT_EQ(rows[0]["physics"]["iterations"], 10) << rows[0].dump();
  EXPECT_EQ(rows[0]["physics"]["warm_start"], true) << rows[0].dump();
  EXPECT_EQ(rows[1]["physics"]["warm_start"], false) << rows[1].dump();
}

// Physics that explodes is reported in the JSON and stops with a non-zero status.
TEST(Cli, DivergedPhysicsStopsWithNonZeroStatus) {
  const Result r = run("sim --robot " + std::string(EBBA_TEST_DATA_DIR) +
                       "/robots/unstable --track flat --duration 2");
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("\"diverged\": true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("diverged at t ="), std::string::npos) << r.out;
}

// `walk --trace`: one CSV row per control period from the start to the end of the walk, the last
// row where the report says the walk ended, each leg's phase and contact; a path that cannot be
// written is refused naming --trace, before anything runs.
TEST(Cli, WalkTraceHasARowPerControlPeriodEndingWhereTheReportEnds) {
  const std::string trace = (fs::temp_directory_path() / "ebba_walk_trace.csv").string();
  fs::remove(trace);
  const Result r =
      run("walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 3 "
          "--seed 2 --trace " +
              trace,
          false);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  std::string header;
  const auto rows = readCsv(trace, &header);
  EXPECT_EQ(header, kTraceHeader);
  for (const auto& cells : rows) ASSERT_EQ(cells.size(), 15u);
  // 300 periods of 10 ms, and the final state once more.
  ASSERT_EQ(rows.size(), 301u);
  EXPECT_DOUBLE_EQ(std::stod(rows.front()[0]), 0.0);
  EXPECT_NEAR(std::stod(rows.back()[0]), 3.0, 1e-9);
  for (size_t i = 1; i + 1 < rows.size(); ++i) {
    EXPECT_NEAR(std::stod(rows[i][0]) - std::stod(rows[i - 1][0]), 0.01, 1e-6) << i;
  }
  EXPECT_NEAR(std::stod(rows.back()[1]), report["base_end"]["x"].get<double>(), 1e-4);
  EXPECT_NEAR(std::stod(rows.back()[7]), 0.1, 1e-9);  // the commanded vx
  // Walking: the robot moved forward, legs swung (lower case l/h/d) and stood (upper case S).
  EXPECT_GT(std::stod(rows.back()[1]) - std::stod(rows.front()[1]), 0.15);
  bool swung = false, stood = false;
  for (const auto& row : rows) {
    const std::string& legs = row[14];
    ASSERT_EQ(legs.find_first_not_of("sSlLhHdD!"), std::string::npos) << legs;
    swung |= legs.find_first_of("lhd") != std::string::npos;
    stood |= legs.find('S') != std::string::npos;
    EXPECT_EQ(row[12], "0");  // never tipped on flat ground
  }
  EXPECT_TRUE(swung);
  EXPECT_TRUE(stood);
  // The report's account of the velocity (its physics: the Walking tests) and the drive limits,
  // keyed by the robot's joint names.
  for (const char* k : {"joints", "targets", "rotation", "slip", "unsupported", "sum"}) {
    ASSERT_EQ(report["stance_velocity_mps"][k].size(), 2u) << k;
  }
  EXPECT_GE(report["stance_velocity_mps"]["supported_share"].get<double>(), 0.0);
  EXPECT_LE(report["stance_velocity_mps"]["loaded_share"].get<double>(), 1.0);
  ASSERT_TRUE(report["drive_limit_share"]["speed"].is_object());
  ASSERT_TRUE(report["drive_limit_share"]["torque"].is_object());
  std::set<std::string> driven;
  const auto robot = ebba::app::loadScenario("hexapod", "flat").robot;
  for (int j : robot->actuated) driven.insert(robot->joints[j].name);
  for (const char* limit : {"speed", "torque"}) {
    for (const auto& [name, share] : report["drive_limit_share"][limit].items()) {
      EXPECT_EQ(driven.count(name), 1u) << name;
      EXPECT_GT(share.get<double>(), 0.0);
      EXPECT_LE(share.get<double>(), 1.0);
    }
  }
  fs::remove(trace);
  const Result bad =
      run("walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 1 "
          "--trace /nonexistent/dir/t.csv");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("--trace"), std::string::npos) << bad.out;
  const Result guard =
      run("walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 1 --lift-guard 11");
  EXPECT_EQ(guard.status, 2) << guard.out;
  EXPECT_NE(guard.out.find("--lift-guard: 11 is out of range"), std::string::npos) << guard.out;
  EXPECT_EQ(report["controller"]["lift_guard_s"], 0.0);       // off unless asked for
  EXPECT_EQ(report["controller"]["edr_inhibition"], "axes");  // the thesis' rule unless asked for
  // The feedback gains are named where they are not those walked before they were options (the
  // pair keys of libraries generated before them hold this object), and checked like the
  // others: today's default attitude gain (0, not the 0.25 of then) is named.
  EXPECT_EQ(report["controller"]["attitude_gain"], 0.0);
  EXPECT_FALSE(report["controller"].contains("gravity_com_rate"));
  const Result gain =
      run("walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 1 --attitude-gain 1.5");
  EXPECT_EQ(gain.status, 2) << gain.out;
  EXPECT_NE(gain.out.find("--attitude-gain: 1.5 is out of range"), std::string::npos) << gain.out;
  const Result rate = run(
      "walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 1 --gravity-com-rate -1");
  EXPECT_EQ(rate.status, 2) << rate.out;
  EXPECT_NE(rate.out.find("--gravity-com-rate"), std::string::npos) << rate.out;
  // A value without its option, or a flag given a value, is an error naming it (it was ignored:
  // `--follow-hold 2 0.5` walked at 2 and said nothing of the 0.5).
  const Result stray =
      run("walk --robot hexapod --track flat --follow-path --duration 1 --follow-hold 2 0.5");
  EXPECT_EQ(stray.status, 2) << stray.out;
  EXPECT_NE(stray.out.find("walk: unexpected argument '0.5'"), std::string::npos) << stray.out;
  const Result flagValue =
      run("walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 1 --no-edr yes");
  EXPECT_EQ(flagValue.status, 2) << flagValue.out;
  EXPECT_NE(flagValue.out.find("walk: unexpected argument 'yes'"), std::string::npos)
      << flagValue.out;
  // The follower's hold while nothing is recorded: checked, and named in the report.
  const Result hold =
      run("walk --robot hexapod --track flat --follow-path --duration 1 "
          "--follow-hold 11");
  EXPECT_EQ(hold.status, 2) << hold.out;
  EXPECT_NE(hold.out.find("--follow-hold: 11 is out of range"), std::string::npos) << hold.out;
  const Result held =
      run("walk --robot hexapod --track flat --follow-path --duration 1 --follow-hold 1.5");
  ASSERT_EQ(held.status, 0) << held.out;
  EXPECT_EQ(nlohmann::json::parse(held.out)["follow_hold_cycles"], 1.5);
  const Result tuned =
      run("walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 1 --attitude-gain 0.5 "
          "--gravity-com-rate 2");
  ASSERT_EQ(tuned.status, 0) << tuned.out;
  const nlohmann::json tunedReport = nlohmann::json::parse(tuned.out);
  EXPECT_EQ(tunedReport["controller"]["attitude_gain"], 0.5);
  EXPECT_EQ(tunedReport["controller"]["gravity_com_rate"], 2.0);
  const Result rule = run(
      "walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 1 --edr-inhibition diag");
  EXPECT_EQ(rule.status, 2) << rule.out;
  EXPECT_NE(rule.out.find("--edr-inhibition must be axes or corner, got 'diag'"), std::string::npos)
      << rule.out;
  // A controller file gives them at once, by a shipped file's name; single options override it.
  const Result file =
      run("walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 1 --controller "
          "quadruped_rough --attitude-gain 0.5");
  ASSERT_EQ(file.status, 0) << file.out;
  const nlohmann::json fileReport = nlohmann::json::parse(file.out)["controller"];
  EXPECT_EQ(fileReport["edr_inhibition"], "corner");
  EXPECT_EQ(fileReport["lift_guard_s"], 1.0);
  EXPECT_EQ(fileReport["gravity_com_rate"], 2.0);
  EXPECT_EQ(fileReport["attitude_gain"], 0.5);  // the option, not the file's 0
  const std::string badFile = (fs::temp_directory_path() / "ebba_cli_controller.yaml").string();
  std::ofstream(badFile) << "edr_inhibition: corner\ngravity_com_rate: 30\n";
  const Result bad2 =
      run("walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 1 "
          "--controller " +
          badFile + " --gravity-com-rate 2");
  EXPECT_EQ(bad2.status, 2) << bad2.out;
  EXPECT_NE(bad2.out.find(badFile + ":2: field 'gravity_com_rate': must be a number from 0 to 20"),
            std::string::npos)
      << bad2.out;
  fs::remove(badFile);
  const Result none =
      run("walk --robot hexapod --track flat --velocity 0.1,0,0 --duration 1 --controller nope");
  EXPECT_EQ(none.status, 2) << none.out;
  EXPECT_NE(none.out.find("nope: cannot open file"), std::string::npos) << none.out;
}
