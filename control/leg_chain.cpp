#include "control/leg_chain.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ebba::control {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Rotation by angle about a unit axis (Rodrigues), without the generality of AngleAxis.
Eigen::Matrix3d axisRotation(const Eigen::Vector3d& a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  Eigen::Matrix3d r;
  r << t * a.x() * a.x() + c, t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), t * a.y() * a.y() + c, t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), t * a.z() * a.z() + c;
  return r;
}

}  // namespace

LegChain::LegChain(const RobotDescription& robot, int leg) : leg_(leg) {
  if (leg < 0 || leg >= static_cast<int>(robot.legs.size())) {
    throw std::out_of_range("LegChain: robot '" + robot.name + "' has no leg " +
                            std::to_string(leg));
  }
  const LegSpec& spec = robot.legs[leg];
  name_ = spec.name;
  const std::string what = "LegChain: leg '" + name_ + "' of robot '" + robot.name + "': ";
  if (spec.joints.size() > static_cast<size_t>(kMaxLegDof)) {
    throw std::invalid_argument(what + "more than " + std::to_string(kMaxLegDof) + " joints");
  }
  // Walk from the foot link up to the base, collecting the joints on the way.
  std::vector<int> path;  // joint indices, foot to base
  for (int link = spec.foot_link; link != robot.base_link;) {
    if (link < 0 || link >= static_cast<int>(robot.links.size())) {
      throw std::invalid_argument(what + "the foot link does not hang below the base link");
    }
    const int j = robot.links[link].parent_joint;
    if (j < 0) throw std::invalid_argument(what + "the foot link does not hang below the base");
    path.push_back(j);
    link = robot.joints[j].parent_link;
  }
  std::reverse(path.begin(), path.end());

  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed part since the last joint
  for (const int j : path) {
    const JointSpec& js = robot.joints[j];
    pending = pending * js.origin;
    length_ += js.origin.translation().norm();
    if (!js.actuated()) continue;
    const size_t k = joint_index_.size();
    if (k >= spec.joints.size() || spec.joints[k] != j) {
      throw std::invalid_argument(what + "actuated joint '" + js.name +
                                  "' between the base and the foot is not one of the leg's "
                                  "joints (or the leg's joint order differs from the URDF)");
    }
    joint_index_.push_back(j);
    actuated_index_.push_back(robot.actuatedIndex(j));
    fixed_rotation_.push_back(pending.linear());
    fixed_translation_.push_back(pending.translation());
    axis_.push_back(js.axis.normalized());
    pending = Eigen::Isometry3d::Identity();
  }
  if (joint_index_.size() != spec.joints.size()) {
    throw std::invalid_argument(what + "not all of its joints lie between the base and the foot");
  }
  tip_ = pending.translation();
  const Eigen::Isometry3d foot_in_last_joint = pending;
  dof_ = static_cast<int>(joint_index_.size());

  lower_.resize(dof_);
  upper_.resize(dof_);
  stand_.resize(dof_);
  for (int i = 0; i < dof_; ++i) {
    const JointSpec& js = robot.joints[joint_index_[i]];
    const bool bounded = js.kind == JointKind::Revolute;
    lower_[i] = bounded ? js.lower : -kInf;
    upper_[i] = bounded ? js.upper : kInf;
    const int a = actuated_index_[i];
    stand_[i] = a >= 0 && a < static_cast<int>(robot.stand_pose.size()) ? robot.stand_pose[a] : 0;
  }
  stand_ = clampToLimits(stand_);
  preferred_ = stand_;
  if (length_ <= 0.0) length_ = 1.0;  // degenerate chain: keep the damping scale finite
  for (const CollisionSpec& c : robot.links[spec.foot_link].collisions) {
    if (c.kind == CollisionKind::Sphere) {
      foot_radius_ = c.size.x();
      // The foot point is the sphere's centre, which URDFs may put off the link origin
      // (ANYmal's foot frame is at the contact point).
      tip_ = foot_in_last_joint * c.origin.translation();
      break;
    }
  }
}

bool LegChain::withinLimits(const Eigen::Ref<const Eigen::VectorXd>& q, double slack) const {
  if (q.size() != dof_) return false;
  for (int i = 0; i < dof_; ++i) {
    if (!(q[i] >= lower_[i] - slack && q[i] <= upper_[i] + slack)) return false;
  }
  return true;
}

Eigen::VectorXd LegChain::clampToLimits(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

void LegChain::setPreferredPosture(const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != dof_ || !q.allFinite()) {
    throw std::invalid_argument("LegChain::setPreferredPosture: expected " + std::to_string(dof_) +
                                " finite angles for leg '" + name_ + "'");
  }
  preferred_ = clampToLimits(q);
}

Eigen::Vector3d LegChain::forward(const double* q, Jacobian* J) const {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, kMaxLegDof> origins, axes;
  for (int i = 0; i < dof_; ++i) {
    p.noalias() += R * fixed_translation_[i];
    R = R * fixed_rotation_[i];
    if (J) {
      origins.col(i) = p;
      axes.col(i).noalias() = R * axis_[i];
    }
    R = R * axisRotation(axis_[i], q[i]);
  }
  const Eigen::Vector3d foot = p + R * tip_;
  if (J) {
    J->resize(3, dof_);
    for (int i = 0; i < dof_; ++i) {
      J->col(i) = axes.col(i).cross(foot - origins.col(i));
    }
  }
  return foot;
}

Eigen::Vector3d LegChain::footPosition(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (q.size() != dof_) {
    throw std::invalid_argument("LegChain::footPosition: expected " + std::to_string(dof_) +
                                " angles for leg '" + name_ + "'");
  }
  return forward(q.data(), nullptr);
}

Eigen::Matrix3Xd LegChain::jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (q.size() != dof_) {
    throw std::invalid_argument("LegChain::jacobian: expected " + std::to_string(dof_) +
                                " angles for leg '" + name_ + "'");
  }
  Jacobian J;
  forward(q.data(), &J);
  return J;
}

// One iteration's step dq from q for the position error e:
//   dq = J_f^T (J_f J_f^T + lambda^2 I)^-1 e'  +  N_f g (q_pref - q)  +  d_locked
// Task part: damped least squares over the free joints, lambda^2 from the manipulability
// w = sqrt(det(J J^T)) (Nakamura & Hanafusa 1986: lambda^2 = lambda_0^2 (1 - w / w_0)^2 below
// w_0) plus the Levenberg-Marquardt term mu raised by rejected steps. Secondary objective: the
// preferred posture projected into the null space N_f of the free joints' Jacobian, faded out
// near singularities where that projector becomes ill-defined. Joint limits: clamping loop
// (Baerlocher & Boulic): a joint the step would push past a limit is locked at the limit, its
// motion is subtracted from the task, and the step is recomputed for the remaining joints.
double LegChain::step(const LegVector& q, const Jacobian& J, const Eigen::Vector3d& e, double mu,
                      double posture_gain, const IkOptions& options, LegVector& dq,
                      double& null_step) const {
  const double L = length_;
  Eigen::Vector3d ec = e;
  const double emax = options.max_error_step * L, en = e.norm();
  if (en > emax) ec *= emax / en;

  const Eigen::Matrix3d A = J * J.transpose();
  const double w = std::sqrt(std::max(0.0, A.determinant())) / (L * L * L);
  const double w0 = options.manipulability_threshold;
  const double floor2 = 1e-10 * L * L;
  double lambda2 = mu + floor2, fade = 1.0;
  if (w < w0) {
    // Scaled down with the error (as in Levenberg-Marquardt): near the target the steps are
    // small anyway, and a target close to a singular configuration is still reached quickly.
    const double r = 1.0 - w / w0, l0 = options.damping * L;
    lambda2 += l0 * l0 * r * r * std::min(1.0, en / emax);
    fade = (w / w0) * (w / w0);
  }
  LegVector z = (preferred_ - q) * fade;

  bool locked[kMaxLegDof] = {};
  LegVector d = LegVector::Zero(dof_), nz(dof_);
  Jacobian Jf = J;
  double null_max = 0.0;
  for (int pass = 0; pass <= dof_; ++pass) {
    const Eigen::Vector3d er = ec - J * d;
    const Eigen::Matrix3d Af = Jf * Jf.transpose();
    const Eigen::LDLT<Eigen::Matrix3d> task(Af + lambda2 * Eigen::Matrix3d::Identity());
    dq = d + Jf.transpose() * task.solve(er);
    null_max = 0.0;
    if (posture_gain > 0.0) {
      const Eigen::LDLT<Eigen::Matrix3d> proj(Af + floor2 * Eigen::Matrix3d::Identity());
      nz = z - Jf.transpose() * proj.solve(Jf * z);
      null_max = nz.lpNorm<Eigen::Infinity>();
      dq += posture_gain * nz;
    }
    bool again = false;
    for (int i = 0; i < dof_; ++i) {
      if (locked[i]) continue;
      const double qi = q[i] + dq[i];
      if (qi > upper_[i] || qi < lower_[i]) {
        locked[i] = true;
        d[i] = (qi > upper_[i] ? upper_[i] : lower_[i]) - q[i];
        Jf.col(i).setZero();
        z[i] = 0.0;
        again = true;
      }
    }
    if (!again) break;
  }
  for (int i = 0; i < dof_; ++i) {
    dq[i] = std::clamp(q[i] + dq[i], lower_[i], upper_[i]) - q[i];
  }
  const double m = dq.lpNorm<Eigen::Infinity>();
  null_step = posture_gain * null_max;
  if (m > options.max_step) {
    dq *= options.max_step / m;
    null_step *= options.max_step / m;
  }
  return null_max;
}

IkResult LegChain::solveInPlace(const Eigen::Vector3d& target, LegVector& q,
                                const IkOptions& options) const {
  if (q.size() != dof_) q = preferred_;
  for (int i = 0; i < dof_; ++i) {
    if (!std::isfinite(q[i])) q[i] = preferred_[i];
    q[i] = std::clamp(q[i], lower_[i], upper_[i]);
  }
  IkResult r;
  if (!target.allFinite()) {
    r.error = kInf;
    return r;
  }
  r = solveFrom(target, q, options);
  // Restarts from fixed seeds spread over the joint ranges (Halton sequence, one prime per
  // joint), for targets the seed's basin does not reach; the best result wins.
  static constexpr int kPrimes[kMaxLegDof] = {2, 3, 5, 7, 11, 13, 17, 19};
  LegVector qs(dof_);
  for (int k = 1; k <= options.restarts && !r.converged; ++k) {
    for (int i = 0; i < dof_; ++i) {
      double h = 0.0, f = 1.0;
      for (int n = k; n > 0; n /= kPrimes[i]) {
        f /= kPrimes[i];
        h += f * (n % kPrimes[i]);
      }
      const bool bounded = std::isfinite(lower_[i]) && std::isfinite(upper_[i]);
      qs[i] = bounded ? lower_[i] + h * (upper_[i] - lower_[i]) : preferred_[i] + (h - 0.5) * 6.0;
    }
    const IkResult rs = solveFrom(target, qs, options);
    if (rs.converged || rs.error < r.error) {
      r.error = rs.error;
      r.converged = rs.converged;
      q = qs;
    }
    r.iterations += rs.iterations;
  }
  return r;
}

IkResult LegChain::solveFrom(const Eigen::Vector3d& target, LegVector& q,
                             const IkOptions& options) const {
  IkResult r;
  const double tol = options.tolerance, L = length_;
  const double mu_min = 1e-6 * L * L;
  Jacobian J, Jn;
  Eigen::Vector3d e = target - forward(q.data(), &J);
  double err = e.norm();
  LegVector best = q, dq(dof_), qn(dof_);
  double best_err = err;
  // The posture step is a null-space gradient step of adaptive gain, not an exact optimizer: it
  // may fight the task, or overshoot the optimum on the solution manifold where the task's
  // curvature is large, or crawl where the manifold is flat. The gain is halved while the error
  // does not shrink or (on target) the distance to the preferred posture grows, and doubled (up
  // to kMaxGain) while, on target, the posture improves but its step hardly shrinks.
  constexpr double kMaxGain = 8.0;
  double mu = 0.0, posture_gain = options.posture_gain, last_null_step = 0.0;
  double cost_before = (q - preferred_).squaredNorm();
  int it = 0, stalled = 0;
  for (; it < options.max_iterations; ++it) {
    double gain = posture_gain, null_step = 0.0;
    const double err_before = err;
    bool accepted = false, done = false;
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
      const double projected = step(q, J, e, mu, gain, options, dq, null_step);
      if (attempt == 0 && err < tol && projected < options.posture_tolerance) {
        done = true;  // on target and the posture settled
        break;
      }
      if (dq.lpNorm<Eigen::Infinity>() < 1e-12) break;  // nothing left to move
      qn = q + dq;
      const Eigen::Vector3d en = target - forward(qn.data(), &Jn);
      const double errn = en.norm();
      // A null-space move changes the error to second order only: allow that much.
      if (errn <= err + L * null_step * null_step || errn < 0.5 * tol) {
        accepted = true;
        q = qn;
        J = Jn;
        e = en;
        err = errn;
        mu = mu * 0.1 < mu_min * 1e-3 ? 0.0 : mu * 0.1;
      } else {
        mu = std::max(mu * 10.0, mu_min);
        gain = 0.0;
      }
    }
    if (accepted && options.posture_gain > 0.0) {
      const double cost = (q - preferred_).squaredNorm();
      const double attempted = std::min(err_before, options.max_error_step * L);
      if (err >= tol) {
        if (err > err_before - 0.3 * attempted) posture_gain *= 0.5;
      } else if (err_before < tol) {
        if (cost > cost_before) {
          posture_gain *= 0.5;
        } else if (null_step > 0.7 * last_null_step) {
          posture_gain = std::min(2.0 * posture_gain, kMaxGain);
        }
      }
      cost_before = cost;
      last_null_step = null_step;
    }
    if (err < best_err || err < tol) {
      best = q;
      best_err = err;
    }
    // Off target and hardly improving (an unreachable target, or a local minimum at a limit):
    // the closest point is found to a few micrometres; stop.
    stalled = err >= tol && err_before - err < 1e-5 * L ? stalled + 1 : 0;
    if (done || !accepted || stalled >= 3) break;
  }
  if (err >= tol && best_err < err) {
    q = best;
    err = best_err;
  }
  r.error = err;
  r.converged = err < tol;
  r.iterations = it;
  return r;
}

IkResult LegChain::inverse(const Eigen::Vector3d& target,
                           const Eigen::Ref<const Eigen::VectorXd>& seed,
                           const IkOptions& options) const {
  LegVector q = seed.size() == dof_ ? LegVector(seed) : LegVector(preferred_);
  IkResult r = solveInPlace(target, q, options);
  r.q = q;
  return r;
}

}  // namespace ebba::control
