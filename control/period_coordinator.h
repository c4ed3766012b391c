// The CPG clock (thesis 3.3.2): the period generator advances a normalized clock by
// t_inc = t_period / t_cycle per control period (eq. 3.3); the period coordinator starts it,
// and stops it only once every leg stands, then resets it to where the stop was requested, so
// that walking resumes with the leg that was scheduled to lift off next.
#pragma once

namespace ebba::control {

class PeriodCoordinator {
 public:
  enum class State { Stopped, Running, Stopping };

  // Eq. 3.3: the clock increment of one control period.
  static double increment(double t_period, double t_cycle) {
    return t_cycle > 0.0 ? t_period / t_cycle : 0.0;
  }

  // One control period. `move` says whether walking is requested; `all_in_stance` whether
  // every leg is on the ground (from the limb controllers of the previous period).
  void update(double t_period, double t_cycle, bool move, bool all_in_stance);

  // The clock in cycles, continuous (not wrapped): leg l is at clock() + offset_l.
  double clock() const { return clock_; }
  State state() const { return state_; }
  bool running() const { return state_ != State::Stopped; }
  // Legs may start a new swing only while walking is requested.
  bool liftAllowed() const { return state_ == State::Running; }
  // The clock value at which the last stop was requested.
  double stopClock() const { return stop_clock_; }

 private:
  State state_ = State::Stopped;
  double clock_ = 0.0;
  double stop_clock_ = 0.0;
};

}  // namespace ebba::control
