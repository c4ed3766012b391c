#include "control/period_coordinator.h"

namespace ebba::control {

void PeriodCoordinator::update(double t_period, double t_cycle, bool move, bool all_in_stance) {
  switch (state_) {
    case State::Stopped:
      if (!move) return;
      state_ = State::Running;
      break;
    case State::Running:
      if (!move) {
        state_ = State::Stopping;
        stop_clock_ = clock_;
      }
      break;
    case State::Stopping:
      if (move) {
        state_ = State::Running;  // walking again before everything stood: just go on
      } else if (all_in_stance) {
        // Everything stands: stop, and rewind so the leg scheduled at the stop lifts first.
        state_ = State::Stopped;
        clock_ = stop_clock_;
        return;
      }
      break;
  }
  clock_ += increment(t_period, t_cycle);
}

}  // namespace ebba::control
