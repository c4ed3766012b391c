// ebba record: a scripted operator drives a track and the station records its experiences
// into a behavior library, so that operator knowledge bases can be produced headless.
#include <cstdio>
#include <iostream>

#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/station/scripted_recording.h"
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

struct RecordRequest {
  std::string robot, track, schedule;
  PhysicsChoice physics;
  SessionOptions session;
};

RecordRequest parse(const std::vector<std::string>& argv) {
  Args args(argv, "record");
  RecordRequest r;
  r.robot = args.required("robot");
  r.track = args.required("track");
  SessionOptions& so = r.session;
  so.library = args.required("library");
  so.recorder.operator_name = args.required("operator");
  r.schedule = args.required("schedule");
  so.station.sim.seed = static_cast<uint64_t>(args.integer("seed", 0, 0, (1LL << 53)));
  so.recorder.setup = args.str("setup", "sim");
  so.recorder.label = args.str("label", "");
  so.recorder.session = args.str("session", "");
  perceptionArgs(args, "record", so.station.evaluation);
  controllerArgs(args, "record", so.station.control);
  r.physics = physicsArgs(args, "record");
  args.finish();
  so.recording = true;
  return r;
}

using RecordResult = RecordingResult;

RecordResult compute(const RecordRequest& r) {
  const Scenario sc = loadScenario(r.robot, r.track);
  SessionOptions so = r.session;
  so.station.sim.physics = r.physics.forRobot(*sc.robot, "record");
  return recordScripted(sc, r.schedule, so, 0.0, printExperience,
                        [](const control::ClampReport& c) {
                          std::cerr << "record: " << c.name << " = " << c.requested
                                    << " clamped to " << c.applied << "\n";
                        });
}

void render(const RecordResult& r, const std::string& library) {
  std::printf(
      "recorded %lld experiences of %lld behaviors in %.1f s simulated (%lld cycles discarded: "
      "blending or incomplete), falls %d, library %s\n",
      r.stored, r.behaviors, r.time_s, r.discarded, r.falls, library.c_str());
  const RunScores& s = r.scores;
  std::printf(
      "scores: accuracy %.1f %%  efficiency %.1f %%  stability %.1f %%  failures %d  completed %s  "
      "overall %.1f %%  time %.1f s\n",
      s.accuracy, s.efficiency, s.stability, s.failures, s.completed ? "yes" : "no", s.overall,
      r.time_s);
}

int cmdRecord(const std::vector<std::string>& argv) {
  const RecordRequest req = parse(argv);
  const RecordResult r = compute(req);
  if (r.diverged) {
    std::cerr << "record: error: the physics diverged at t = " << r.time_s << " s\n";
    return 3;
  }
  render(r, req.session.library);
  return 0;
}

}  // namespace

EBBA_COMMAND(
    "record", "a scripted operator drives a track; experiences go into a library",
    "ebba record --robot R --track T --library FILE --operator NAME --schedule FILE.yaml\n"
    "            [--seed N=0] [--setup sim] [--label L] [--session S]\n"
    "            [--perception sensed|ground-truth] [--perception-pose truth|odometry]\n"
    "            [--edr-inhibition axes|corner] [--lift-guard S=0] [--lift-guard-margin M]\n"
    "            [--attitude-gain K=0] [--gravity-com-rate R=1] [--controller FILE]\n"
    "            [PHYSICS: --physics robot|rigid, --step ... as ebba sim --help]\n"
    "  The controller options as ebba walk --help gives them (default: the thesis').\n"
    "  The schedule (YAML): drive: follow-path|velocity, velocity: [vx, vy, vrot_deg_s],\n"
    "  max_velocity, duration_s, changes: [{at_s | at_path_m, behavior: {name: value},\n"
    "  preset: FILE.yaml, velocity: [..]}]. The library is created if missing.",
    cmdRecord);

}  // namespace ebba::app
