// PerformanceEvaluator: the robot's self-evaluation of every evaluation cycle (thesis 3.4): the
// ten performance features p of eqs. 3.11-3.16 from its own sensors, reduced per cycle (4.3).
#pragma once

#include <vector>

#include "adaptation/evaluation_sample.h"
#include "adaptation/features.h"
#include "adaptation/support_polygon.h"
#include "core/robot_description.h"

namespace ebba::adaptation {

// The ten performance features in the storage units of features.h (thesis order). NaN marks a
// feature the cycle gave no data for (e.g. epd of a robot that did not move).
struct PerformanceValues {
  double velocity_x = 0.0;    // m/s, robot heading frame (eq. 3.11)
  double velocity_y = 0.0;    // m/s
  double velocity_rot = 0.0;  // deg/s about gravity
  double body_height = 0.0;   // m (eq. 3.12)
  double body_width = 0.0;    // m (eq. 3.12)
  double ssm = 0.0;           // m (eq. 3.13)
  double dsa = 0.0;           // deg (eq. 3.13)
  double power = 0.0;         // W (eq. 3.14)
  double epd = 0.0;           // Wh/m (eq. 3.15)
  double vibration = 0.0;     // (rad/s)^2 (eq. 3.16)

  Performance toArray() const;
  static PerformanceValues fromArray(const Performance& p);
};

// What else one cycle measured: for scoring, telemetry and tests.
struct CycleStatistics {
  int samples = 0;
  int odometry_steps = 0;     // sample pairs with at least one foot in contact in both
  double duration_s = 0.0;    // sum of dt
  double odometry_s = 0.0;    // sum of dt over the odometry steps (the velocity denominator)
  double dx = 0.0, dy = 0.0;  // m: integrated displacement in the heading frame
  double dyaw_rad = 0.0;      // integrated heading change
  double arc_length_m = 0.0;  // sum of the average arc lengths of eq. 3.15
  double energy_j = 0.0;      // sum of power * dt
  double ssm_min = 0.0, dsa_min_deg = 0.0, power_max = 0.0;  // extremes over the cycle
};

// The terms of the power model (eq. 3.14) for one sample, W. What a real joint of a brushless DC
// motor with a harmonic drive draws, summed over the joints (see the .cpp for each term's source).
struct PowerTerms {
  double electronics_w = 0.0;        // central electronics (constant)
  double drive_electronics_w = 0.0;  // joint controllers and drivers (constant per joint)
  double mechanical_w = 0.0;         // positive mechanical power through the gear
  double copper_w = 0.0;             // I^2 R of the motor current
  double friction_w = 0.0;           // no-load running losses of motor and gear
  double total() const;
  PowerTerms& operator+=(const PowerTerms& o);
  PowerTerms& operator*=(double k);  // e.g. by dt: the energies of the terms (J)
};

struct PerformanceOptions {
  // Heading change per step: w * (gyro about gravity, trapezoidal) + (1 - w) * (difference of
  // the IMU orientation's yaw). Both are IMU measurements; the gyro is smooth, the orientation
  // difference telescopes over the cycle (its noise does not accumulate).
  double gyro_yaw_weight = 0.5;
  // Below this arc length of a cycle (m) the robot did not move and epd is undefined (NaN).
  double min_arc_length_m = 1e-3;
};

class PerformanceEvaluator {
 public:
  explicit PerformanceEvaluator(const RobotDescription& robot, const PerformanceOptions& = {});

  // One control period. Its dt belongs to the current cycle; odometry uses the previous sample
  // (also across cycle boundaries).
  void add(const EvaluationSample& s);
  // The features of the cycle since the last finishCycle() (or reset()), then starts the next
  // cycle. Velocities, power, epd are time integrals over the cycle; the others are means over
  // its samples (see the .cpp for each feature's definition).
  PerformanceValues finishCycle();
  // Live values of the last sample (the "continuously measured metric" of eq. 3.15: velocities
  // of the last step, the instantaneous epd = power * t_period / arc), for telemetry.
  PerformanceValues current() const { return current_; }
  // What finishCycle() would return now, without resetting.
  PerformanceValues cycleSoFar() const;
  // Statistics of the cycle in progress, and of the last finished one.
  const CycleStatistics& cycleStatistics() const { return acc_.stats; }
  const CycleStatistics& lastCycle() const { return last_; }
  // Forgets everything, including the previous sample (e.g. after a robot reset).
  void reset();

  // The power model (eq. 3.14), W: the central electronics plus, per joint with drive class d,
  //   e_d + max(0, tau dq) / eta_d + R_d (tau / (k_t,d N_d eta_d))^2 + tau_0,d N_d |dq|
  // (joint electronics, mechanical power through the gear, copper losses, no-load losses).
  double power(const EvaluationSample& s) const { return powerTerms(s).total(); }
  PowerTerms powerTerms(const EvaluationSample& s) const;

 private:
  struct Accumulator {
    CycleStatistics stats;
    double height_sum = 0.0, width_sum = 0.0, ssm_sum = 0.0, dsa_sum = 0.0, vib_sum = 0.0;
    int height_n = 0, width_n = 0, ssm_n = 0, dsa_n = 0;
  };

  PerformanceValues values(const Accumulator& a) const;

  PowerSpec power_spec_;
  PerformanceOptions options_;

  Accumulator acc_;
  CycleStatistics last_;
  PerformanceValues current_;

  // Previous sample (odometry) and scratch buffers, kept to avoid allocating per sample.
  bool have_prev_ = false;
  double prev_yaw_ = 0.0, prev_yaw_rate_ = 0.0;
  std::vector<Eigen::Vector3d> prev_feet_;  // foot centres, heading frame of the previous sample
  std::vector<bool> prev_contact_;
  std::vector<Eigen::Vector3d> feet_, support_;
  SupportPolygon polygon_;
};

}  // namespace ebba::adaptation
