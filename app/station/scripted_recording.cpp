#include "app/station/scripted_recording.h"

#include <algorithm>

#include "app/station/record_schedule.h"

namespace ebba::app {

RecordingResult recordScripted(const Scenario& sc, const std::string& schedule_file,
                               SessionOptions so, double max_time_s,
                               const std::function<void(const adaptation::Experience&)>& on_stored,
                               const std::function<void(const control::ClampReport&)>& on_clamp) {
  const control::BehaviorSchema schema = control::BehaviorSchema::fromRobot(*sc.robot);
  RecordSchedule schedule = RecordSchedule::load(schedule_file, schema);
  so.station.follow_max_velocity_x = schedule.max_velocity;
  so.recording = true;
  Session session(sc, so);
  if (on_stored) session.onStored(on_stored);
  Station& station = session.station();
  control::Behavior b = schema.defaults();
  station.controller().setBehaviorImmediately(b);
  if (schedule.follow_path) {
    session.apply(command::FollowPath{true});
  } else {
    session.apply(command::Drive{schedule.velocity});
  }
  // The scripted operator's behavior changes, at times or path positions. The Station sets
  // the robot back after a tip-over or a bounds exit (reset_on_failure).
  const Session::DriveResult res = session.drive(
      max_time_s > 0.0 ? std::min(max_time_s, schedule.duration_s) : schedule.duration_s,
      schedule.follow_path, [&](Session& s) {
        for (const auto& c : schedule.applyDue(s.station(), b)) {
          if (on_clamp) on_clamp(c);
        }
      });
  RecordingResult out;
  out.diverged = res.diverged;
  out.time_s = station.time();
  const ExperienceRecorder& rec = *session.recorder();
  adaptation::ExperienceFilter f;
  f.setup = rec.options().setup;
  f.operator_name = rec.options().operator_name;
  f.session = rec.options().session;
  out.stored = rec.stored();
  out.behaviors = rec.library().stats(f).behaviors;
  out.discarded = station.evaluation().cyclesDiscarded();
  out.falls = station.status().falls;
  out.scores = session.view()->scores;
  return out;
}

}  // namespace ebba::app
