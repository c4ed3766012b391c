#include "control/robot_kinematics.h"

#include <stdexcept>
#include <string>

namespace ebba::control {

RobotKinematics::RobotKinematics(const RobotDescription& robot)
    : dof_(static_cast<int>(robot.actuated.size())), stand_(robot.stand_pose) {
  stand_.resize(dof_, 0.0);
  leg_of_.assign(dof_, -1);
  k_of_.assign(dof_, -1);
  for (int i = 0; i < static_cast<int>(robot.legs.size()); ++i) {
    legs_.emplace_back(robot, i);
    const std::vector<int>& idx = legs_.back().actuatedIndices();
    for (int k = 0; k < static_cast<int>(idx.size()); ++k) {
      leg_of_.at(idx[k]) = i;
      k_of_.at(idx[k]) = k;
    }
  }

  // Links in parents-first order (a breadth-first walk from the base), for centerOfMass().
  std::vector<int> order{robot.base_link}, slot(robot.links.size(), -1);
  for (size_t n = 0; n < order.size(); ++n) {
    for (const int j : robot.links[order[n]].child_joints)
      order.push_back(robot.joints[j].child_link);
  }
  links_.reserve(order.size());
  for (size_t n = 0; n < order.size(); ++n) {
    const LinkSpec& ls = robot.links[order[n]];
    slot[order[n]] = static_cast<int>(n);
    LinkNode node;
    node.mass = ls.mass;
    node.com = ls.com;
    if (n > 0) {
      const JointSpec& js = robot.joints[ls.parent_joint];
      node.parent = slot[js.parent_link];
      node.origin = js.origin;
      node.axis = js.axis.normalized();
      if (js.actuated()) node.actuated = robot.actuatedIndex(ls.parent_joint);
    }
    links_.push_back(node);
    total_mass_ += ls.mass;
  }
}

Eigen::VectorXd RobotKinematics::legJoints(int leg, const std::vector<double>& q) const {
  const std::vector<int>& idx = legs_.at(leg).actuatedIndices();
  Eigen::VectorXd out(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) out[k] = q.at(idx[k]);
  return out;
}

void RobotKinematics::setLegJoints(int leg, const Eigen::Ref<const Eigen::VectorXd>& q_leg,
                                   std::vector<double>& q) const {
  const std::vector<int>& idx = legs_.at(leg).actuatedIndices();
  if (q_leg.size() != static_cast<Eigen::Index>(idx.size())) {
    throw std::invalid_argument("RobotKinematics::setLegJoints: expected " +
                                std::to_string(idx.size()) + " angles");
  }
  for (size_t k = 0; k < idx.size(); ++k) q.at(idx[k]) = q_leg[k];
}

void RobotKinematics::setPreferredPosture(const std::vector<double>& q) {
  if (static_cast<int>(q.size()) != dof_) {
    throw std::invalid_argument("RobotKinematics::setPreferredPosture: expected " +
                                std::to_string(dof_) + " angles");
  }
  for (int i = 0; i < legCount(); ++i) legs_[i].setPreferredPosture(legJoints(i, q));
}

Eigen::Vector3d RobotKinematics::footPosition(int leg, const std::vector<double>& q) const {
  const LegChain& c = legs_.at(leg);
  LegVector ql(c.dof());
  for (int k = 0; k < c.dof(); ++k) ql[k] = q.at(c.actuatedIndices()[k]);
  return c.footPosition(ql);
}

std::vector<Eigen::Vector3d> RobotKinematics::footPositions(const std::vector<double>& q) const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(legs_.size());
  for (int i = 0; i < legCount(); ++i) out.push_back(footPosition(i, q));
  return out;
}

bool RobotKinematics::inverse(const std::vector<Eigen::Vector3d>& targets, std::vector<double>& q,
                              const IkOptions& options, std::vector<IkResult>* results) const {
  if (targets.size() != legs_.size()) {
    throw std::invalid_argument("RobotKinematics::inverse: expected " +
                                std::to_string(legs_.size()) + " targets, got " +
                                std::to_string(targets.size()));
  }
  if (static_cast<int>(q.size()) != dof_) q = stand_;
  if (results) results->resize(legs_.size());
  bool all = true;
  for (int i = 0; i < legCount(); ++i) {
    const LegChain& c = legs_[i];
    const std::vector<int>& idx = c.actuatedIndices();
    LegVector ql(c.dof());
    for (int k = 0; k < c.dof(); ++k) ql[k] = q[idx[k]];
    const IkResult r = c.solveInPlace(targets[i], ql, options);
    for (int k = 0; k < c.dof(); ++k) q[idx[k]] = ql[k];
    all = all && r.converged;
    if (results) {
      (*results)[i].error = r.error;
      (*results)[i].converged = r.converged;
      (*results)[i].iterations = r.iterations;
    }
  }
  return all;
}

Eigen::Vector3d RobotKinematics::centerOfMass(const std::vector<double>& q) const {
  if (static_cast<int>(q.size()) != dof_) {
    throw std::invalid_argument("RobotKinematics::centerOfMass: expected " + std::to_string(dof_) +
                                " angles");
  }
  // Eq. 3.5: accumulate sum m_i r_i and sum m_i over the link frames of forward kinematics.
  std::vector<Eigen::Isometry3d> pose(links_.size(), Eigen::Isometry3d::Identity());
  Eigen::Vector3d moment = links_[0].mass * links_[0].com;
  for (size_t n = 1; n < links_.size(); ++n) {
    const LinkNode& l = links_[n];
    pose[n] = pose[l.parent] * l.origin;
    if (l.actuated >= 0) pose[n].rotate(Eigen::AngleAxisd(q[l.actuated], l.axis));
    moment += l.mass * (pose[n] * l.com);
  }
  return total_mass_ > 0.0 ? Eigen::Vector3d(moment / total_mass_) : Eigen::Vector3d::Zero();
}

}  // namespace ebba::control
