// ebba record: a scripted operator drives a track and the station records its experiences
// into a behavior library, so that operator knowledge bases can be produced headless.
#include <cstdio>
#include <iostream>

#include "app/cli/cli.h"
#include "app/station/experience_recorder.h"
#include "app/station/record_schedule.h"
#include "app/station/run_scorer.h"
#include "app/station/scenario.h"
#include "app/station/station.h"
#include "core/input_error.h"

namespace ebba::app {
namespace {

void printExperience(const adaptation::Experience& e) {
  const auto& p = e.p;
  const auto& z = e.z;
  using control::Param;
  std::printf(
      "experience %lld t=%.2f s cycle=%.2f s | t_cycle=%.2f phase_shift=%.2f step_x=%.3f "
      "step_z=%.3f turn=%.3f | slope_x=%.1f slope_y=%.1f obstacle=%.3f rough=%.1f | vx=%.3f "
      "vy=%.3f vrot=%.2f h=%.3f w=%.3f ssm=%.3f dsa=%.1f power=%.1f epd=%.2f vib=%.4f\n",
      static_cast<long long>(e.id), e.sim_time, e.cycle_duration, e.b[Param::t_cycle],
      e.b[Param::phase_shift], e.b[Param::step_length_x], e.b[Param::step_length_z],
      e.b[Param::turn_rate], z[0], z[1], z[2], z[3], p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7],
      p[8], p[9]);
  std::fflush(stdout);
}

int cmdRecord(const std::vector<std::string>& argv) {
  Args args(argv, "record");
  const std::string robot = args.required("robot");
  const std::string track = args.required("track");
  RecorderOptions ro;
  ro.library = args.required("library");
  ro.operator_name = args.required("operator");
  const std::string scheduleFile = args.required("schedule");
  const long long seed = args.integer("seed", 0);
  ro.setup = args.str("setup", "sim");
  ro.label = args.str("label", "");
  ro.session = args.str("session", "");
  args.finish();

  const Scenario sc = loadScenario(robot, track);
  const control::BehaviorSchema schema = control::BehaviorSchema::fromRobot(*sc.robot);
  RecordSchedule schedule = RecordSchedule::load(scheduleFile, schema);
  StationOptions opt;
  opt.sim.seed = static_cast<uint64_t>(seed);
  opt.follow.max_velocity_x = schedule.max_velocity;
  Station station(sc, opt);
  ExperienceRecorder recorder(sc.robot->name, ro);
  station.addExperienceListener(
      [&](Station&, const adaptation::Experience& e) { printExperience(recorder.store(e)); });
  control::Behavior b = schema.defaults();
  station.controller().setBehaviorImmediately(b);
  if (schedule.follow_path) {
    station.setFollowPath(true);
  } else {
    station.setVelocity(schedule.velocity);
  }
  RunScorer scorer(station);
  long long steps = 0;
  while (station.time() < schedule.duration_s) {
    // The scripted operator's behavior changes, at times or path positions.
    const double s = station.follower().project(station.status().base.position.head<2>()).s;
    for (auto& ch : schedule.changes) {
      if (ch.applied) continue;
      if ((ch.at_s && station.time() + 1e-9 >= *ch.at_s) || (ch.at_path_m && s >= *ch.at_path_m)) {
        ch.applied = true;
        for (const auto& [i, v] : ch.parameters) b[i] = v;
        for (const auto& c : station.setBehavior(b)) {
          std::cerr << "record: " << c.name << " = " << c.requested << " clamped to " << c.applied
                    << "\n";
        }
        if (ch.velocity) station.setVelocity(*ch.velocity);
      }
    }
    if (!station.step()) {
      std::cerr << "record: error: the physics diverged at t = " << station.time() << " s\n";
      return 3;
    }
    // The Station sets the robot back after a tip-over or a bounds exit (reset_on_failure).
    if (++steps % station.controlEvery() == 0) scorer.sample(station);
    if (schedule.follow_path && station.status().path_done) break;
  }
  scorer.sample(station);  // the final state (the path may have just been completed)
  const auto stats = recorder.library().stats([&] {
    adaptation::ExperienceFilter f;
    f.setup = ro.setup;
    f.operator_name = ro.operator_name;
    f.session = recorder.options().session;
    return f;
  }());
  std::printf(
      "recorded %lld experiences of %lld behaviors in %.1f s simulated (%lld cycles discarded: "
      "blending or incomplete), falls %d, library %s\n",
      static_cast<long long>(recorder.stored()), static_cast<long long>(stats.behaviors),
      station.time(), station.evaluation().cyclesDiscarded(), station.status().falls,
      ro.library.c_str());
  const RunScores sc2 = scorer.scores();
  std::printf(
      "scores: accuracy %.1f %%  efficiency %.1f %%  stability %.1f %%  failures %d  completed %s  "
      "overall %.1f %%  time %.1f s\n",
      sc2.accuracy, sc2.efficiency, sc2.stability, sc2.failures, sc2.completed ? "yes" : "no",
      sc2.overall, station.time());
  return 0;
}

}  // namespace

EBBA_COMMAND("record", "a scripted operator drives a track; experiences go into a library",
             "ebba record --robot R --track T --library FILE --operator NAME --schedule FILE.yaml\n"
             "            [--seed N=0] [--setup sim] [--label L] [--session S]\n"
             "  The schedule (YAML): drive: follow-path|velocity, velocity: [vx, vy, vrot_deg_s],\n"
             "  max_velocity, duration_s, changes: [{at_s | at_path_m, behavior: {name: value},\n"
             "  preset: FILE.yaml, velocity: [..]}]. The library is created if missing.",
             cmdRecord);

}  // namespace ebba::app
