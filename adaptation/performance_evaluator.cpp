#include "adaptation/performance_evaluator.h"
#include "core/rotation.h"
#include "core/units.h"

#include <algorithm>
#include <cmath>
#include <limits>

// Definitions of the ten features (thesis 3.4) and their per-cycle reduction (4.3).
//
// Frames: the robot frame (RobotFrame, fixed to the root link) and the gravity-aligned heading
// frame (origin at the robot frame, z against gravity, x the robot's x projected on the
// horizontal plane). The IMU orientation R (robot -> world) gives the tilt R_t = R_z(-yaw) R
// that maps robot-frame vectors into the heading frame; its yaw is used only as a difference.
//
// velocity_x, velocity_y, velocity_rot (eq. 3.11): contact point odometry after Schwendner and
// Joyeux 2011, as the thesis' robots use. A foot in contact in two consecutive samples k-1, k is
// fixed in the world, so the body displacement in the heading frame of k-1 is
//   dx_i = q_i(k-1) - R_z(dpsi) q_i(k),   q_i = R_t p_i   (p_i from forward kinematics),
// averaged over those feet; the heading change dpsi fuses the gyro's rate about gravity with
// the IMU orientation's yaw difference (PerformanceOptions::gyro_yaw_weight). The cycle's
// velocities are the integrated displacement and heading change divided by the time of the
// odometry steps: the time-weighted mean (velocity_rot in deg/s, Table 5.1).
//
// body_width (eq. 3.12): max(t_l,y) - min(t_l,y) over all feet in the robot frame, as the
// thesis defines it; mean over the cycle's samples.
// body_height (eq. 3.12 and the Appendix: "z-distance from LocoFrame to RobotFrame"): the mean
// height of the robot frame above the contact points (foot centre minus radius) of the stance
// feet, in the heading frame. Eq. 3.12 averages all feet in the robot frame ignoring the
// rotation; using the stance feet and the tilt removes the swing height and the inclination,
// and equals eq. 3.12 for a level body with every foot down. Mean over the cycle's samples.
//
// ssm (eq. 3.13, McGhee and Iswandhi 1979): the smallest horizontal distance from the COM
// (eq. 3.5, projected along gravity) to the edges of the support polygon (convex hull of the
// contact points of the feet in contact), negative outside. dsa (eq. 3.13, Papadopoulos and Rey
// 2000): the force-angle margin on the same polygon with the net force at the COM taken from
// the IMU: gravity plus inertia, f = m (g - a) = -m * specific force, in degrees. Both are
// means over the cycle's samples, as every performance feature is: the thesis characterizes a
// cycle by the averaged values over the entire step cycle (6.3) and names the maximum only for
// obstacle_height (4.3). The minimum is kept in CycleStatistics for scoring.
//
// power (eq. 3.14: "the overall power needed by all joints as well as all sensor and processing
// units"): what the supply delivers, modelled per joint as a brushless DC motor with a harmonic
// drive and its own joint electronics, as SpaceClimber's and Charlie's joints are (thesis 3.2:
// motor, FPGA, position, velocity and current sensors per joint), with the drive class of
// RobotDescription::power (datasheet values; the robots' figures and sources are in
// resources/robots/README.md). Per joint, at output torque tau and speed dq:
//  * joint electronics e: the FPGA controller, the motor driver's quiescent draw, encoders and
//    current sensing, constant whether the joint moves or not;
//  * mechanical power max(0, tau dq) / eta: the motor supplies the output power and the gear's
//    load-dependent losses (efficiency eta). Drives that do not regenerate dissipate negative
//    work in the drive, so braking neither draws nor returns supply energy (|tau dq| would
//    count it as consumption, tau dq would refund it);
//  * copper losses R I^2 with the motor current I = tau / (k_t N eta): holding a load costs
//    current through the gear ratio N even at rest (k_t torque constant, R terminal
//    resistance);
//  * no-load losses tau_0 N |dq|: the motor's and the harmonic drive's no-load running torque
//    tau_0 (bearing and iron losses, flexing the wave generator), at the motor speed N |dq|.
// Plus the central electronics (computer, IMU, laser scanner, force sensors, communication). The
// thesis names the consequence (7.2): very slow walking is inefficient because of the power
// needed just to hold the posture and feed the electronics. Cycle value: energy / duration, i.e.
// the time-weighted mean.
//
// epd (eq. 3.15): power * t_period / (average arc length) per step; the average arc length is
// the mean over the feet in contact of the horizontal displacement each foot makes relative to
// the robot to produce the measured translation and rotation, |dx + (R_z(dpsi) - I) q_i|, so a
// turn on the spot moves every foot by r_i |dpsi| and stays finite. Summing numerator and
// denominator over the cycle (energy of the cycle / arc length of the cycle) instead of
// averaging the per-step ratios keeps the value finite when single steps hardly move; it is
// NaN below PerformanceOptions::min_arc_length_m. Converted from J/m to Wh/m (Table 5.1).
//
// vibration (eq. 3.16 and the Appendix: "angular velocity of body around x- and y-axis"):
// |phi_dot_robot - phi_dot_body|^2 over the x and y components of the gyro minus the desired
// body rate, (rad/s)^2 (features.h; Table 5.1 prints g/s, but the thesis defines the feature
// from the rotational velocity, not the accelerometer). Mean over the cycle's samples.

namespace ebba::adaptation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRadToDeg = rad2deg(1.0);
constexpr double kJoulePerWh = 3600.0;

double wrapAngle(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

double finiteOrNaN(double v) {
  return std::isfinite(v) ? v : kNaN;
}

}  // namespace

Performance PerformanceValues::toArray() const {
  return {velocity_x, velocity_y, velocity_rot, body_height, body_width,
          ssm,        dsa,        power,        epd,         vibration};
}

PerformanceValues PerformanceValues::fromArray(const Performance& p) {
  PerformanceValues v;
  v.velocity_x = p[0];
  v.velocity_y = p[1];
  v.velocity_rot = p[2];
  v.body_height = p[3];
  v.body_width = p[4];
  v.ssm = p[5];
  v.dsa = p[6];
  v.power = p[7];
  v.epd = p[8];
  v.vibration = p[9];
  return v;
}

PerformanceEvaluator::PerformanceEvaluator(const RobotDescription& robot,
                                           const PerformanceOptions& options)
    : power_spec_(robot.power), options_(options) {
  const size_t legs = std::max<size_t>(robot.legs.size(), 8);
  prev_feet_.reserve(legs);
  prev_contact_.reserve(legs);
  feet_.reserve(legs);
  support_.reserve(legs);
  reset();
}

void PerformanceEvaluator::reset() {
  acc_ = Accumulator{};
  acc_.stats.ssm_min = acc_.stats.dsa_min_deg = kInf;
  acc_.stats.power_max = -kInf;
  last_ = CycleStatistics{};
  current_ = PerformanceValues{};
  have_prev_ = false;
  prev_feet_.clear();
  prev_contact_.clear();
}

double PowerTerms::total() const {
  return electronics_w + drive_electronics_w + mechanical_w + copper_w + friction_w;
}

PowerTerms& PowerTerms::operator+=(const PowerTerms& o) {
  electronics_w += o.electronics_w;
  drive_electronics_w += o.drive_electronics_w;
  mechanical_w += o.mechanical_w;
  copper_w += o.copper_w;
  friction_w += o.friction_w;
  return *this;
}

PowerTerms& PowerTerms::operator*=(double k) {
  electronics_w *= k;
  drive_electronics_w *= k;
  mechanical_w *= k;
  copper_w *= k;
  friction_w *= k;
  return *this;
}

PowerTerms PerformanceEvaluator::powerTerms(const EvaluationSample& s) const {
  PowerTerms t;
  t.electronics_w = power_spec_.electronics_w;
  const size_t n = std::min(s.tau.size(), power_spec_.drive_of_joint.size());
  for (size_t j = 0; j < n; ++j) {
    const int d = power_spec_.drive_of_joint[j];
    if (d < 0) continue;
    const DriveSpec& drive = power_spec_.drives[static_cast<size_t>(d)];
    const double tau = s.tau[j];
    // A torque without a velocity reading still costs the electronics and the copper losses.
    const double dq = j < s.dq.size() ? s.dq[j] : 0.0;
    t.drive_electronics_w += drive.electronics_w;
    t.mechanical_w += std::max(0.0, tau * dq) / drive.gear_efficiency;
    const double current = tau / drive.outputTorquePerAmp();
    t.copper_w += drive.resistance_ohm * current * current;
    t.friction_w += drive.no_load_torque_nm * drive.gear_ratio * std::fabs(dq);
  }
  return t;
}

void PerformanceEvaluator::add(const EvaluationSample& s) {
  const double dt = s.dt > 0.0 && std::isfinite(s.dt) ? s.dt : 0.0;
  const Eigen::Matrix3d r = s.orientation.normalized().toRotationMatrix();
  const double yaw = yawOf(r);
  const Eigen::Matrix3d tilt = rotZ(-yaw) * r;  // robot -> heading frame
  const double yaw_rate = (r * s.gyro).z();     // about gravity (rad/s)
  const size_t n = s.foot_pos.size();
  auto inContact = [&s](size_t i) { return i < s.contact.size() && s.contact[i]; };

  feet_.resize(n);
  for (size_t i = 0; i < n; ++i) feet_[i] = tilt * s.foot_pos[i];

  PerformanceValues now;
  CycleStatistics& st = acc_.stats;

  // body_width (eq. 3.12): all feet, robot frame.
  now.body_width = kNaN;
  if (n > 0) {
    double lo = kInf, hi = -kInf;
    for (const auto& p : s.foot_pos) {
      lo = std::min(lo, p.y());
      hi = std::max(hi, p.y());
    }
    now.body_width = hi - lo;
    acc_.width_sum += now.body_width;
    ++acc_.width_n;
  }

  // body_height: stance feet' contact points below the robot frame, heading frame.
  support_.clear();
  double height_sum = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (!inContact(i)) continue;
    const Eigen::Vector3d contact_point = feet_[i] - s.foot_radius * Eigen::Vector3d::UnitZ();
    support_.push_back(contact_point);
    height_sum -= contact_point.z();
  }
  now.body_height = support_.empty() ? kNaN : height_sum / static_cast<double>(support_.size());
  if (!support_.empty()) {
    acc_.height_sum += now.body_height;
    ++acc_.height_n;
  }

  // ssm and dsa on the support polygon (eq. 3.13).
  polygon_.build(support_);
  const Eigen::Vector3d com = tilt * s.com;
  Eigen::Vector3d force = -(tilt * s.accel);  // gravity + inertia per unit mass
  if (!(force.norm() > 1e-6)) force = -Eigen::Vector3d::UnitZ();
  now.ssm = polygon_.staticMargin(com.head<2>());
  now.dsa = polygon_.forceAngleMargin(com, force) * kRadToDeg;
  if (std::isfinite(now.ssm)) {
    acc_.ssm_sum += now.ssm;
    ++acc_.ssm_n;
    st.ssm_min = std::min(st.ssm_min, now.ssm);
  }
  if (std::isfinite(now.dsa)) {
    acc_.dsa_sum += now.dsa;
    ++acc_.dsa_n;
    st.dsa_min_deg = std::min(st.dsa_min_deg, now.dsa);
  }

  // power (eq. 3.14) and vibration (eq. 3.16).
  now.power = power(s);
  st.energy_j += now.power * dt;
  st.power_max = std::max(st.power_max, now.power);
  const Eigen::Vector3d rate_error = s.gyro - s.desired_body_rate;
  now.vibration = rate_error.x() * rate_error.x() + rate_error.y() * rate_error.y();
  acc_.vib_sum += now.vibration;

  // Contact odometry (eq. 3.11) and the average arc length of eq. 3.15.
  now.velocity_x = now.velocity_y = now.velocity_rot = now.epd = kNaN;
  if (have_prev_) {
    const double w = options_.gyro_yaw_weight;
    const double dpsi =
        w * 0.5 * (yaw_rate + prev_yaw_rate_) * dt + (1.0 - w) * wrapAngle(yaw - prev_yaw_);
    const Eigen::Matrix3d rz = rotZ(dpsi);
    Eigen::Vector3d dx = Eigen::Vector3d::Zero();
    int m = 0;
    const size_t both = std::min(n, prev_feet_.size());
    for (size_t i = 0; i < both; ++i) {
      if (!inContact(i) || !prev_contact_[i]) continue;
      dx += prev_feet_[i] - rz * feet_[i];
      ++m;
    }
    if (m > 0) {
      dx /= m;
      double arc = 0.0;
      for (size_t i = 0; i < both; ++i) {
        if (!inContact(i) || !prev_contact_[i]) continue;
        arc += (dx + rz * feet_[i] - feet_[i]).head<2>().norm();
      }
      arc /= m;
      ++st.odometry_steps;
      st.odometry_s += dt;
      st.dx += dx.x();
      st.dy += dx.y();
      st.dyaw_rad += dpsi;
      st.arc_length_m += arc;
      if (dt > 0.0) {
        now.velocity_x = dx.x() / dt;
        now.velocity_y = dx.y() / dt;
        now.velocity_rot = dpsi / dt * kRadToDeg;
      }
      if (arc > 1e-9) now.epd = now.power * dt / kJoulePerWh / arc;
    }
  }

  ++st.samples;
  st.duration_s += dt;
  current_ = now;

  have_prev_ = true;
  prev_yaw_ = yaw;
  prev_yaw_rate_ = yaw_rate;
  prev_feet_.assign(feet_.begin(), feet_.end());
  prev_contact_.resize(n);
  for (size_t i = 0; i < n; ++i) prev_contact_[i] = inContact(i);
}

PerformanceValues PerformanceEvaluator::values(const Accumulator& a) const {
  const CycleStatistics& st = a.stats;
  PerformanceValues v;
  auto mean = [](double sum, int count) { return count > 0 ? sum / count : kNaN; };
  v.velocity_x = st.odometry_s > 0.0 ? st.dx / st.odometry_s : kNaN;
  v.velocity_y = st.odometry_s > 0.0 ? st.dy / st.odometry_s : kNaN;
  v.velocity_rot = st.odometry_s > 0.0 ? st.dyaw_rad / st.odometry_s * kRadToDeg : kNaN;
  v.body_height = mean(a.height_sum, a.height_n);
  v.body_width = mean(a.width_sum, a.width_n);
  v.ssm = mean(a.ssm_sum, a.ssm_n);
  v.dsa = mean(a.dsa_sum, a.dsa_n);
  v.power = st.duration_s > 0.0 ? st.energy_j / st.duration_s : kNaN;
  v.epd = st.arc_length_m >= options_.min_arc_length_m && st.arc_length_m > 0.0
              ? st.energy_j / kJoulePerWh / st.arc_length_m
              : kNaN;
  v.vibration = mean(a.vib_sum, st.samples);
  return v;
}

PerformanceValues PerformanceEvaluator::cycleSoFar() const {
  return values(acc_);
}

PerformanceValues PerformanceEvaluator::finishCycle() {
  const PerformanceValues v = values(acc_);
  last_ = acc_.stats;
  last_.ssm_min = finiteOrNaN(last_.ssm_min);
  last_.dsa_min_deg = finiteOrNaN(last_.dsa_min_deg);
  last_.power_max = finiteOrNaN(last_.power_max);
  acc_ = Accumulator{};
  acc_.stats.ssm_min = acc_.stats.dsa_min_deg = kInf;
  acc_.stats.power_max = -kInf;
  return v;
}

}  // namespace ebba::adaptation
