// RobotKinematics: the kinematics of a whole robot for the control: one LegChain per leg,
// mapped onto the full joint vector (RobotDescription::actuated order), foot positions, IK of
// all legs at once and the centre of mass of eq. 3.5.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "control/leg_chain.h"
#include "core/robot_description.h"

namespace ebba::control {

class RobotKinematics {
 public:
  // Copies what it needs from the description (it may be destroyed afterwards). Throws like
  // LegChain for a leg whose chain cannot be built.
  explicit RobotKinematics(const RobotDescription& robot);

  int legCount() const { return static_cast<int>(legs_.size()); }
  const LegChain& leg(int i) const { return legs_.at(i); }
  // Size of the full joint vector (RobotDescription::actuated).
  int dof() const { return dof_; }
  const std::vector<double>& standPose() const { return stand_; }
  double totalMass() const { return total_mass_; }

  // Index maps: position in the full joint vector of joint k of leg i, and the inverse (leg and
  // k of full index a; leg -1 for a joint that belongs to no leg).
  int fullIndex(int leg, int k) const { return legs_.at(leg).actuatedIndices().at(k); }
  int legOfFullIndex(int a) const { return leg_of_.at(a); }
  int jointInLegOfFullIndex(int a) const { return k_of_.at(a); }
  // A leg's angles out of a full vector, and back into it.
  Eigen::VectorXd legJoints(int leg, const std::vector<double>& q) const;
  void setLegJoints(int leg, const Eigen::Ref<const Eigen::VectorXd>& q_leg,
                    std::vector<double>& q) const;

  // The preferred posture of every leg's IK, from a full joint vector (default: stand pose).
  void setPreferredPosture(const std::vector<double>& q);

  // Foot points (foot sphere centres, see LegChain::footPosition) in the base frame, per leg,
  // for a full joint vector q (size dof()).
  std::vector<Eigen::Vector3d> footPositions(const std::vector<double>& q) const;
  Eigen::Vector3d footPosition(int leg, const std::vector<double>& q) const;

  // IK of all legs: targets[i] is leg i's foot point in the base frame. q (size dof(); another
  // size means the stand pose) is the seed on entry and holds the solution on return; joints of
  // no leg are left untouched. results (optional) receives each leg's status (q not filled).
  // Returns true if every leg converged. Never throws for unreachable targets.
  bool inverse(const std::vector<Eigen::Vector3d>& targets, std::vector<double>& q,
               const IkOptions& options = {}, std::vector<IkResult>* results = nullptr) const;

  // Centre of mass in the base frame for a full joint vector q (thesis eq. 3.5):
  //   r_COM = sum_i m_i r_i / sum_i m_i
  // over all links i of the robot (body, leg segments, feet), r_i the COM of link i in the base
  // frame, i.e. the translation of the homogeneous matrix of eq. 3.5 after dividing by sum m_i.
  Eigen::Vector3d centerOfMass(const std::vector<double>& q) const;

 private:
  struct LinkNode {     // a link in parents-first order, for the COM pass
    int parent = -1;    // link index, -1 for the base
    int actuated = -1;  // full-vector index of the parent joint, -1 if fixed
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    double mass = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
  };

  std::vector<LegChain> legs_;
  int dof_ = 0;
  std::vector<double> stand_;
  std::vector<int> leg_of_, k_of_;
  std::vector<LinkNode> links_;  // base first, parents before children
  double total_mass_ = 0.0;
};

}  // namespace ebba::control
