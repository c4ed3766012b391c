// The Session, headless: what the station window used to compute itself (mode, recording,
// runs per mode, the configurator's ranking and model slice, errors of commands) is the
// Session's and testable without a display.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <unistd.h>

#include "adaptation/case_based_configurator.h"
#include "app/station/configurator_options.h"
#include "app/station/session.h"
#include "app/station/station_runner.h"
#include "control/velocity_helper.h"
#include "core/input_error.h"

using namespace ebba;
using namespace ebba::app;
namespace fs = std::filesystem;

namespace {

std::string tempLibrary(const std::string& tag) {
  const std::string lib = (fs::temp_directory_path() / ("ebba_session_" + tag + ".ebba")).string();
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(lib + ext);
  return lib;
}

// A short straight track: the follower finishes it in about 20 s.
std::string shortTrack() {
  const fs::path track = fs::temp_directory_path() / "ebba_session_short.yaml";
  std::ofstream f(track);
  f << "name: short\nstart: {x: 0, y: 0, yaw_deg: 0}\nbounds: {x: [-2, 4], y: [-2, 2]}\n"
       "path: [[0, 0], [1.0, 0]]\n";
  return track.string();
}

// A library with the experiences of 40 s of path following on flat ground, recorded once per
// test process (ctest runs the tests of this file in parallel processes).
const std::string& recordedLibrary() {
  static const std::string lib = [] {
    const std::string path = tempLibrary("recorded_" + std::to_string(::getpid()));
    SessionOptions o;
    o.library = path;
    o.recording = true;
    o.recorder.operator_name = "fixture";
    Session s(loadScenario("hexapod", "flat"), o);
    s.apply(command::FollowPath{true});
    s.drive(40.0, false);
    return path;
  }();
  return lib;
}

}  // namespace

TEST(Mode, TableNamesParseAndLabels) {
  ASSERT_EQ(modes().size(), 3u);
  for (const ModeInfo& m : modes()) {
    EXPECT_EQ(parseMode(m.name), m.mode);
    EXPECT_STREQ(modeName(m.mode), m.name);
    EXPECT_EQ(isAutonomous(m.mode), m.mode != Mode::Manual);
  }
  EXPECT_STREQ(modeLabel(Mode::CaseBased), "autonomous case-based");
  try {
    parseMode("auto", "--mode");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--mode"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("manual, cbr, model"), std::string::npos);
  }
}

TEST(Session, WithoutALibraryRecordingAndAutonomousModesAreRefused) {
  Session s(loadScenario("hexapod", "flat"), SessionOptions{});
  EXPECT_THROW(s.apply(command::SetRecording{true}), InputError);
  EXPECT_THROW(s.apply(command::SetMode{Mode::CaseBased}), InputError);
  EXPECT_EQ(s.mode(), Mode::Manual);
  // Posted, the failure reaches the view instead of stopping the station.
  s.post(command::SetMode{Mode::ModelBased});
  s.station().step();
  const auto v = s.view();
  EXPECT_EQ(v->mode, Mode::Manual);
  EXPECT_EQ(v->error_count, 1);
  EXPECT_NE(v->error.find("library"), std::string::npos) << v->error;
  EXPECT_FALSE(v->recording);
}

TEST(Session, RecordsEveryEvaluatedCycleIntoTheLibrary) {
  const std::string lib = tempLibrary("record");
  SessionOptions o;
  o.library = lib;
  o.recorder.operator_name = "alice";
  Session s(loadScenario("hexapod", "flat"), o);
  std::vector<std::int64_t> ids;
  s.onStored([&](const adaptation::Experience& e) { ids.push_back(e.id); });
  s.post(command::SetRecording{true});
  s.apply(command::FollowPath{true});
  s.drive(25.0, false);
  const auto v = s.view();
  EXPECT_TRUE(v->recording);
  ASSERT_GT(v->recorded, 0);
  EXPECT_EQ(static_cast<long long>(ids.size()), v->recorded);
  EXPECT_EQ(v->operator_name, "alice");
  auto library = adaptation::BehaviorLibrary::open(lib, "hexapod");
  adaptation::ExperienceFilter f;
  f.setup = "sim";
  f.operator_name = "alice";
  EXPECT_EQ(library.experienceCount(f), v->recorded);
  // Recording off: nothing more is stored.
  s.apply(command::SetRecording{false});
  const long long before = s.view()->recorded;
  s.drive(35.0, false);
  EXPECT_EQ(s.view()->recorded, before);
}

TEST(Session, EachModeIsScoredAsItsOwnRun) {
  SessionOptions o;
  o.library = tempLibrary("runs");
  Session s(loadScenario("hexapod", "flat"), o);
  s.apply(command::FollowPath{true});
  s.drive(15.0, false);
  EXPECT_GT(s.view()->scores.progress, 0.0);
  EXPECT_EQ(s.view()->run_index, 0);
  s.apply(command::SetMode{Mode::CaseBased});
  s.publishView();
  auto v = s.view();
  ASSERT_EQ(v->finished_runs.size(), 1u);
  EXPECT_EQ(v->finished_runs[0].mode, Mode::Manual);
  EXPECT_GT(v->finished_runs[0].scores.progress, 0.0);
  EXPECT_NEAR(v->finished_runs[0].duration_s, 15.0, 0.02);
  EXPECT_EQ(v->run_index, 1);
  EXPECT_EQ(v->mode, Mode::CaseBased);
  // The new run starts from nothing.
  EXPECT_EQ(v->scores.progress, 0.0);
  s.drive(25.0, false);
  s.apply(command::NewRun{});
  s.publishView();
  v = s.view();
  ASSERT_EQ(v->finished_runs.size(), 2u);
  EXPECT_EQ(v->finished_runs[1].mode, Mode::CaseBased);
}

TEST(Session, TheEndOfThePathRecordsTheRunOnce) {
  Session s(loadScenario("hexapod", shortTrack()), SessionOptions{});
  s.apply(command::FollowPath{true});
  const Session::DriveResult r = s.drive(120.0, true);
  ASSERT_TRUE(r.path_done);
  s.drive(s.station().time() + 2.0, false);  // standing at the end adds no run
  const auto v = s.view();
  ASSERT_EQ(v->finished_runs.size(), 1u);
  EXPECT_TRUE(v->finished_runs[0].scores.completed);
  EXPECT_EQ(v->finished_runs[0].track, "short");
}

TEST(Session, FinishedRunsJoinTheLibrarysRunHistory) {
  const std::string lib = tempLibrary("history");
  SessionOptions o;
  o.library = lib;
  o.recorder.operator_name = "carol";
  {
    Session s(loadScenario("hexapod", shortTrack()), o);
    EXPECT_TRUE(s.view()->history->empty());
    s.apply(command::FollowPath{true});
    ASSERT_TRUE(s.drive(120.0, true).path_done);
  }
  const auto runs = adaptation::BehaviorLibrary::open(lib, "hexapod").runs();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].operator_name, "carol");
  EXPECT_EQ(runs[0].mode, "manual");
  EXPECT_TRUE(runs[0].completed);
  // Its score trace along the path is stored with it: every 0.5 m, ascending, ending where the
  // run ended with the run's own scores.
  const auto trace = adaptation::BehaviorLibrary::open(lib, "hexapod").runTrace(runs[0].id);
  ASSERT_GE(trace.size(), 3u);
  for (size_t i = 1; i < trace.size(); ++i) {
    EXPECT_GT(trace[i].s_m, trace[i - 1].s_m);
    EXPECT_GE(trace[i].t_s, trace[i - 1].t_s);
  }
  EXPECT_LT(trace.front().t_s, 1.0);
  EXPECT_NEAR(trace.back().t_s, runs[0].duration_s, 0.6);
  EXPECT_NEAR(trace.back().overall, runs[0].overall, 1.0);
  // The next session starts with it in its view, trace included.
  Session next(loadScenario("hexapod", shortTrack()), o);
  ASSERT_EQ(next.view()->history->size(), 1u);
  EXPECT_EQ(next.view()->history->front().track, "short");
  ASSERT_TRUE(next.view()->history->front().trace);
  EXPECT_EQ(*next.view()->history->front().trace, trace);
  EXPECT_EQ(next.view()->history->front().library_id, runs[0].id);
  EXPECT_TRUE(next.view()->finished_runs.empty());
}

TEST(Session, TheViewShowsTheRankingTheConfiguratorUsed) {
  SessionOptions o;
  o.library = recordedLibrary();
  o.create_library = false;
  o.mode = Mode::CaseBased;
  Session s(loadScenario("hexapod", "flat"), o);
  s.apply(command::FollowPath{true});
  s.drive(6.0, false);
  const auto v = s.view();
  ASSERT_GE(v->decision.time_s, 0.0);
  ASSERT_FALSE(v->decision.ranking.empty());
  EXPECT_LE(v->decision.ranking.size(), 10u);
  EXPECT_TRUE(v->decision.ranking.front().merged);
  // Recomputed from the decision's own inputs, the configurator ranks the same cases first.
  const auto lib = adaptation::BehaviorLibrary::open(o.library, "hexapod");
  const auto cbr = adaptation::CaseBasedConfigurator::fromLibrary(lib, "sim");
  const auto ranked = cbr.rank("walk", v->decision.commanded, v->decision.z, v->prioritization, 10);
  ASSERT_FALSE(ranked.empty());
  ASSERT_EQ(ranked[0].ranking.size(), v->decision.ranking.size());
  for (size_t i = 0; i < ranked[0].ranking.size(); ++i) {
    EXPECT_EQ(ranked[0].ranking[i].case_index, v->decision.ranking[i].case_id) << i;
    EXPECT_DOUBLE_EQ(ranked[0].ranking[i].s_c, v->decision.ranking[i].s_c) << i;
  }
  // The merged behavior is the one that runs (the step lengths follow eq. 3.9).
  const auto& applied = s.station().controller().commandedBehavior();
  EXPECT_EQ(applied[control::Param::t_cycle], v->decision.behavior[control::Param::t_cycle]);
}

TEST(Session, ModelBasedViewCarriesTheSliceAtItsDecision) {
  SessionOptions o;
  o.library = recordedLibrary();
  o.create_library = false;
  o.mode = Mode::ModelBased;
  Session s(loadScenario("hexapod", "flat"), o);
  s.apply(command::FollowPath{true});
  s.drive(4.0, false);
  auto v = s.view();
  ASSERT_GE(v->decision.time_s, 0.0);
  ASSERT_EQ(v->slice.x.size(), static_cast<size_t>(o.slice_steps));
  EXPECT_EQ(v->slice.param, static_cast<int>(control::Param::t_cycle));
  for (double m : v->slice.mean) EXPECT_TRUE(std::isfinite(m));
  // The experiences near the slice are the library's own: (t_cycle, feature) of real ones.
  const auto lib = adaptation::BehaviorLibrary::open(o.library, "hexapod");
  adaptation::ExperienceFilter all;
  all.setup = "sim";
  const auto experiences = lib.experiences(all);
  const auto isExperience = [&](double x, double y, int feature) {
    for (const auto& e : experiences) {
      if (e.b[control::Param::t_cycle] == x && e.p[feature] == y) return true;
    }
    return false;
  };
  ASSERT_FALSE(v->slice.observed_x.empty());
  ASSERT_EQ(v->slice.observed_x.size(), v->slice.observed_y.size());
  EXPECT_LE(v->slice.observed_x.size(), experiences.size());
  for (size_t i = 0; i < v->slice.observed_x.size(); ++i) {
    EXPECT_TRUE(isExperience(v->slice.observed_x[i], v->slice.observed_y[i], 0)) << i;
  }
  // Another feature along the same parameter.
  s.apply(command::SetSliceAxes{static_cast<int>(control::Param::t_cycle), 7});
  s.publishView();
  v = s.view();
  EXPECT_EQ(v->slice.feature, 7);
  ASSERT_EQ(v->slice.x.size(), static_cast<size_t>(o.slice_steps));
  ASSERT_FALSE(v->slice.observed_y.empty());
  for (size_t i = 0; i < v->slice.observed_x.size(); ++i) {
    EXPECT_TRUE(isExperience(v->slice.observed_x[i], v->slice.observed_y[i], 7)) << i;
  }
  EXPECT_THROW(s.apply(command::SetSliceAxes{control::kBehaviorSize, 0}), InputError);
}

TEST(Session, CommandsThatCannotApplyAreErrors) {
  SessionOptions o;
  o.library = recordedLibrary();
  o.create_library = false;
  Session s(loadScenario("hexapod", "flat"), o);
  adaptation::Prioritization zero = adaptation::Prioritization::preset("path_following");
  zero.w.fill(0.0);
  EXPECT_THROW(s.apply(command::SetPrioritization{zero}), InputError);
  EXPECT_THROW(s.apply(command::SetOperator{""}), InputError);
  s.apply(command::SetMode{Mode::CaseBased});
  // The configurator drives: an operator's behavior edit is refused, not silently dropped.
  EXPECT_THROW(s.apply(command::SetBehavior{s.station().controller().schema().defaults()}),
               InputError);
  // A prioritization change reaches the configurator.
  s.apply(command::SetPrioritization{adaptation::Prioritization::preset("efficiency")});
  ASSERT_NE(s.autonomous(), nullptr);
  EXPECT_EQ(s.autonomous()->prioritization().name, "efficiency");
}

TEST(Station, ListenersCanBeRemoved) {
  Station st(loadScenario("hexapod", "flat"));
  int a = 0, b = 0;
  const Station::ListenerId ia = st.addControlListener([&](Station&) { ++a; });
  st.addControlListener([&](Station&) { ++b; });
  st.run(0.05);
  EXPECT_EQ(a, 5);
  EXPECT_EQ(b, 5);
  st.removeListener(ia);
  st.run(0.05);
  EXPECT_EQ(a, 5);
  EXPECT_EQ(b, 10);
}

TEST(VelocitySource, TableAndParse) {
  for (const auto& v : velocitySources()) EXPECT_EQ(parseVelocitySource(v.name), v.id);
  EXPECT_THROW(parseVelocitySource("model"), InputError);
}

// Where the applied step lengths come from, for each source, on the same decision.
class VelocitySourceRun : public ::testing::TestWithParam<VelocitySource> {};

TEST_P(VelocitySourceRun, AppliedBehaviorFollowsTheSource) {
  SessionOptions o;
  o.library = recordedLibrary();
  o.create_library = false;
  o.mode = Mode::CaseBased;
  o.autonomous.velocity_source = GetParam();
  Session s(loadScenario("hexapod", "flat"), o);
  s.apply(command::FollowPath{true});
  s.drive(6.0, false);
  const Decision d = s.autonomous()->lastDecision();
  ASSERT_GE(d.time_s, 0.0);
  const auto& schema = s.station().controller().schema();
  const control::VelocityCommand cmd = s.station().status().command;
  ASSERT_GT(cmd.vx, 0.0);
  using control::Param;
  switch (GetParam()) {
    case VelocitySource::Experience:
      // The case base's behavior as it is, step lengths included.
      EXPECT_EQ(d.applied, d.behavior);
      break;
    case VelocitySource::Eq39: {
      const control::Behavior expect = control::behaviorForVelocity(d.behavior, cmd, schema);
      EXPECT_DOUBLE_EQ(d.applied[Param::step_length_x], expect[Param::step_length_x]);
      EXPECT_NEAR(control::theoreticalVelocity(d.applied).vx, cmd.vx, 1e-9);
      break;
    }
    case VelocitySource::Hybrid: {
      // The library's experiences achieved a known share of eq. 3.9: the step is scaled by it.
      const double r = d.velocity_ratio[0];
      EXPECT_GE(r, 0.5);
      EXPECT_LE(r, 2.0);
      ASSERT_TRUE(std::isfinite(d.expected[0]));
      EXPECT_NEAR(control::theoreticalVelocity(d.applied).vx, cmd.vx / r, 1e-9);
      break;
    }
  }
  // What was applied is what the controller runs toward.
  EXPECT_EQ(s.station().controller().commandedBehavior(), d.applied);
}

INSTANTIATE_TEST_SUITE_P(AllSources, VelocitySourceRun,
                         ::testing::Values(VelocitySource::Experience, VelocitySource::Eq39,
                                           VelocitySource::Hybrid),
                         [](const auto& info) { return std::string(toString(info.param)); });

// The model-based search with the step lengths of eq. 3.9 (--model-step-lengths command):
// what it chose is what is applied, and its prediction is the model's at the applied behavior.
// Searched (the thesis' 6.1), the chosen step length is not the one eq. 3.9 applies.
TEST(ModelStepLengths, TheSearchPredictsTheAppliedBehavior) {
  EXPECT_FALSE(parseModelStepLengths("searched"));
  EXPECT_TRUE(parseModelStepLengths("command"));
  EXPECT_THROW(parseModelStepLengths("eq39"), InputError);
  using control::Param;
  // The decision after 4 s, and the model's predictions at its chosen and its applied behavior.
  struct Seen {
    Decision d;
    adaptation::PerformancePrediction chosen, applied;
  };
  const auto decide = [](bool from_command) {
    SessionOptions o;
    o.library = recordedLibrary();
    o.create_library = false;
    o.mode = Mode::ModelBased;
    o.autonomous.model.step_lengths_from_command = from_command;
    o.autonomous.model.max_seconds = 0.0;  // evaluations only: the same at every load
    Session s(loadScenario("hexapod", "flat"), o);
    s.apply(command::FollowPath{true});
    s.drive(4.0, false);
    Seen seen;
    seen.d = s.autonomous()->lastDecision();
    EXPECT_GE(seen.d.time_s, 0.0);
    EXPECT_GT(s.station().status().command.vx, 0.0);
    seen.chosen = s.autonomous()->model()->predict(seen.d.behavior, seen.d.z);
    seen.applied = s.autonomous()->model()->predict(seen.d.applied, seen.d.z);
    return seen;
  };
  const Seen command = decide(true);
  EXPECT_EQ(command.d.behavior, command.d.applied);
  EXPECT_NEAR(command.d.expected[0], command.applied.mean[0], 1e-9);
  // Searched, the prediction is the one at the chosen behavior, whose step lengths eq. 3.9 then
  // replaces (on this library's flat-ground data by nearly the same).
  const Seen searched = decide(false);
  EXPECT_NE(searched.d.behavior[Param::step_length_x], searched.d.applied[Param::step_length_x]);
  EXPECT_NEAR(searched.d.expected[0], searched.chosen.mean[0], 1e-9);
  // Only with eq. 3.9 as the velocity source, which applies these step lengths.
  SessionOptions bad;
  bad.library = recordedLibrary();
  bad.create_library = false;
  bad.mode = Mode::ModelBased;
  bad.autonomous.model.step_lengths_from_command = true;
  bad.autonomous.velocity_source = VelocitySource::Hybrid;
  EXPECT_THROW(Session(loadScenario("hexapod", "flat"), bad), InputError);
}

// The station window's threading, headless: a StationRunner steps the Session's Station in its
// worker thread as fast as it can while this thread posts commands and reads the published
// views, as the GUI thread does. Every command reaches the station at a step boundary, the
// views advance and stay whole, and the runner pauses where it was asked to (the base for the
// ThreadSanitizer run of issue 16).
TEST(Session, CommandsPostedFromAnotherThreadReachTheRunningStation) {
  SessionOptions o;
  o.library = recordedLibrary();
  o.create_library = false;
  Session s(loadScenario("hexapod", "flat"), o);
  StationRunner runner(s.station());
  runner.setSpeed(0.0);
  runner.pauseAt(6.0);
  runner.start();
  double last = -1.0;
  int views = 0;
  bool posted = false, drove = false;
  for (int i = 0; i < 200000 && !runner.paused(); ++i) {
    const auto v = s.view();
    ASSERT_NE(v, nullptr);
    EXPECT_GE(v->time_s, last);  // views never go back
    if (v->time_s > last) ++views;
    last = v->time_s;
    if (!posted && v->time_s > 1.0) {
      s.post(command::Drive{{0.08, 0.0, 0.0}});
      s.post(command::SetPrioritization{adaptation::Prioritization::preset("efficiency")});
      s.post(command::SetOperator{""});  // refused: reported in a later view
      posted = true;
    }
    if (posted && v->prioritization.name == "efficiency") drove = true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ASSERT_TRUE(runner.paused()) << runner.lastError();
  EXPECT_TRUE(runner.lastError().empty()) << runner.lastError();
  runner.stop();
  EXPECT_NEAR(s.station().time(), 6.0, 0.01);
  EXPECT_GT(views, 10);  // published every 0.1 s of simulated time
  EXPECT_TRUE(drove);
  EXPECT_DOUBLE_EQ(s.station().status().command.vx, 0.08);
  s.publishView();
  EXPECT_EQ(s.view()->prioritization.name, "efficiency");
  EXPECT_GE(s.view()->error_count, 1);
  EXPECT_FALSE(s.view()->error.empty());
}

// The follower holds its commands for whole evaluation cycles only while experiences are kept
// (recorded, or learned by the configurator that drives); otherwise for half a cycle, which keeps
// the robot closer to the path. Both holds are kept between the command changes of a drive.
TEST(Session, TheFollowerHoldsItsCommandsLongerWhileExperiencesAreKept) {
  SessionOptions o;
  o.library = tempLibrary("hold_" + std::to_string(::getpid()));
  o.recorder.operator_name = "hold";
  Session s(loadScenario("hexapod", "flat"), o);
  const Station& st = s.station();
  const StationOptions& so = st.options();
  const auto holdOf = [&](double cycles) {
    return cycles * st.controller().appliedBehavior()[control::Param::t_cycle] +
           so.control.blend_time_s;
  };
  EXPECT_FALSE(st.evaluating());
  EXPECT_FALSE(so.follow_hold_driving_cycles);  // the robot's
  EXPECT_DOUBLE_EQ(st.scenario().robot->follow_hold_cycles, 0.5);
  EXPECT_DOUBLE_EQ(st.followHoldCycles(), 0.5);
  EXPECT_DOUBLE_EQ(st.followHold(), holdOf(0.5));
  s.apply(command::SetRecording{true});
  EXPECT_TRUE(st.evaluating());
  EXPECT_DOUBLE_EQ(st.followHold(), holdOf(so.follow_hold_cycles));
  EXPECT_GT(holdOf(so.follow_hold_cycles), holdOf(0.5) + 1.0);

  // The shortest time between two command changes of the follower over the flat track's turn
  // (with the default t_cycle 2 s and the blend of 2 s: 6 s recorded, 3 s driven).
  const auto shortestChange = [&](double seconds) {
    control::VelocityCommand last = st.status().command;
    double changed_at = -1.0, shortest = 1e9;
    s.drive(st.time() + seconds, false, [&](Session&) {
      const control::VelocityCommand& c = st.status().command;
      if (c.vx != last.vx || c.vrot != last.vrot) {
        const bool stop = c.vx == 0.0 && c.vrot == 0.0;  // at the path's end: not held
        if (changed_at >= 0.0 && !stop) shortest = std::min(shortest, st.time() - changed_at);
        changed_at = st.time();
        last = c;
      }
    });
    return shortest;
  };
  s.apply(command::FollowPath{true});
  const double recorded = shortestChange(60.0);
  EXPECT_GE(recorded, holdOf(so.follow_hold_cycles) - 0.02);
  EXPECT_GT(s.view()->recorded, 5);  // whole cycles of one behavior were evaluated and kept

  s.apply(command::SetRecording{false});
  EXPECT_FALSE(st.evaluating());
  s.apply(command::ResetToPath{});
  const double driven = shortestChange(30.0);
  EXPECT_GE(driven, holdOf(0.5) - 0.02);
  EXPECT_LT(driven, holdOf(so.follow_hold_cycles) - 0.5) << "the short hold was never used";

  // The case-based configurator: learning keeps experiences, driving alone does not.
  s.apply(command::SetMode{Mode::CaseBased});
  EXPECT_FALSE(st.evaluating());
  s.apply(command::SetLearning{true});
  EXPECT_TRUE(st.evaluating());
  s.apply(command::SetLearning{false});
  EXPECT_FALSE(st.evaluating());
}
