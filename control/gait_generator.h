// Gait generator and swing-time limit of the modular CPG (thesis 3.3.2, 3.3.4): the phase
// offset at which each limb starts its swing, from `phase_shift`, and the maximum swing time of
// eq. 3.7/3.8 that keeps a gait free of flight phases.
#pragma once

#include <string>
#include <vector>

namespace ebba::control {

// Legs are ordered in pairs from front to rear, left before right (fl, fr, ml, mr, rl, rr); an
// odd count has a single front limb first (the five-legged gait), which then starts first.
class GaitGenerator {
 public:
  explicit GaitGenerator(int legs);
  int legs() const { return legs_; }
  // The phase in [0, 1) of the robot clock at which each leg lifts off. phase_shift 0 lifts
  // diagonal legs together (trot, tripod); 1 spreads the lift-offs evenly over the cycle (walk,
  // wave gait). Diagonal groups start half a cycle apart; within a group the legs follow each
  // other by phase_shift / N, front to rear. For four legs and phase_shift 1 this is the lateral
  // sequence walk (LF, RH, RF, LH), whose support triangles need the fewest COM crossings.
  std::vector<double> offsets(double phase_shift) const;
  // Eq. 3.8: the largest swing portion without flight phases, 1/2 - phi (1/2 - 1/N).
  double maxSwing(double phase_shift) const;

 private:
  int legs_;
};

// Eq. 3.8 for N limbs.
double maxSwingTime(double phase_shift, int legs);

}  // namespace ebba::control
