#include "adaptation/evaluation_sample.h"

namespace ebba::adaptation {

void fillKinematics(const control::RobotKinematics& kin, EvaluationSample& s) {
  const int n = kin.legCount();
  s.foot_pos.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) s.foot_pos[static_cast<size_t>(i)] = kin.footPosition(i, s.q);
  s.foot_radius = n > 0 ? kin.leg(0).footRadius() : 0.0;
  s.com = kin.centerOfMass(s.q);
}

void fillContactFromForce(double threshold_n, EvaluationSample& s) {
  s.contact.resize(s.foot_force.size());
  // The ground pushes the foot up: in the robot frame of a roughly level body that is +z. The
  // orientation rotates it into the world so that a tilted body still sees its support.
  const Eigen::Matrix3d r = s.orientation.toRotationMatrix();
  for (size_t i = 0; i < s.foot_force.size(); ++i) {
    s.contact[i] = (r * s.foot_force[i]).z() > threshold_n;
  }
}

}  // namespace ebba::adaptation
