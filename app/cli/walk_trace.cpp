#include "app/cli/walk_trace.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/input_error.h"
#include "core/units.h"

namespace ebba::app {

WalkTrace::WalkTrace(const std::string& path) : path_(path) {
  if (path.empty()) return;
  f_.open(path, std::ios::binary | std::ios::trunc);
  if (!f_) throw InputError(path, 0, std::string("--trace: cannot write: ") + std::strerror(errno));
  f_ << "t_s,x,y,z,roll_deg,pitch_deg,yaw_deg,vx_cmd,vrot_cmd_deg,stance_feet,belly_contact,"
        "leg_contact,tipped,falls,legs\n";
}

void WalkTrace::sample(Station& st) {
  if (!f_.is_open()) return;
  const StationStatus& s = st.status();
  const Eigen::Vector3d rpy = s.base.rpy() * rad2deg(1.0);
  const sim::Robot& robot = st.simulation().robot();
  int stance = 0;
  for (const auto& force : robot.sensors().foot_force) stance += force.norm() > 1.0 ? 1 : 0;
  // One letter per leg: its phase (S stance, L lift, H shift, D down), upper case while the
  // controller senses its contact, then '!' where its inverse kinematics missed the target.
  std::string legs;
  for (const auto& l : st.controller().legs()) {
    const char c = l.phase == control::LimbPhase::Stance  ? 's'
                   : l.phase == control::LimbPhase::Lift  ? 'l'
                   : l.phase == control::LimbPhase::Shift ? 'h'
                                                          : 'd';
    legs += l.contact ? static_cast<char>(c - 'a' + 'A') : c;
    if (!l.ik_ok) legs += '!';
  }
  char row[320];
  std::snprintf(row, sizeof row, "%.3f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.4f,%.3f,%d,%d,%d,%d,%d,%s\n",
                st.time(), s.base.position.x(), s.base.position.y(), s.base.position.z(), rpy.x(),
                rpy.y(), rpy.z(), s.command.vx, rad2deg(s.command.vrot), stance,
                robot.bodyTouchesGround() ? 1 : 0, robot.legSegmentTouches() ? 1 : 0,
                s.tipped ? 1 : 0, s.falls, legs.c_str());
  f_ << row;
}

void WalkTrace::close() {
  if (!f_.is_open()) return;
  f_.close();
  if (!f_) throw InputError(path_, 0, "--trace: the file could not be written in full");
}

}  // namespace ebba::app
