#include "sim/robot.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "core/rotation.h"
#include "core/units.h"

namespace ebba::sim {

namespace {

// Within this of a joint stop (rad) a drive's torque is not carried over to the next step.
constexpr double kWarmStopMargin = 0.01;

void setBodyPose(dBodyID b, const Eigen::Isometry3d& t) {
  dBodySetPosition(b, t.translation().x(), t.translation().y(), t.translation().z());
  const Eigen::Quaterniond q(t.linear());
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(b, dq);
  dBodySetLinearVel(b, 0, 0, 0);
  dBodySetAngularVel(b, 0, 0, 0);
}

Eigen::Vector3d vec(const dReal* v) {
  return {v[0], v[1], v[2]};
}

double wrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

}  // namespace

Eigen::Vector3d BaseState::rpy() const {
  const Eigen::Matrix3d r = orientation.toRotationMatrix();
  return {rollOf(r), pitchOf(r), yawOf(r)};
}

Robot::Robot(World& world, const RobotDescription& desc, int robot_index, uint64_t seed)
    : world_(world), desc_(desc), index_(robot_index), rng_(seed) {
  const size_t nl = desc_.links.size();
  const std::vector<Eigen::Isometry3d> p0 =
      desc_.linkPoses(std::vector<double>(desc_.actuated.size(), 0.0));

  // Bodies: the root link and every link moved by a driven joint start a body; links on fixed
  // joints are merged into their parent's body (mass, COM and inertia combined).
  link_body_.assign(nl, -1);
  for (size_t l = 0; l < nl; ++l) {
    const int pj = desc_.links[l].parent_joint;
    if (pj < 0 || desc_.joints[pj].actuated()) {
      link_body_[l] = static_cast<int>(bodies_.size());
      Body b;
      b.root_link = static_cast<int>(l);
      bodies_.push_back(b);
    } else {
      link_body_[l] = link_body_[desc_.joints[pj].parent_link];
    }
  }
  link_in_body_.assign(nl, Eigen::Isometry3d::Identity());
  // The order the ODE bodies are created in decides the order quickstep sweeps the rows in (for
  // its first eight sweeps; it shuffles them from the eighth on). ODE lists a world's bodies newest
  // first and builds each island by a depth-first search from the first body of that list
  // (util.cpp, dxProcessIslands). Created root first (SweepOrder::Creation) the search starts at
  // the last link's body, for the shipped robots the last leg's foot: that leg's rows come first,
  // foot to trunk, every other leg's after them, trunk to foot, an asymmetry that truncated sweeps
  // turn into a steady turn (the hexapod on flat at 10 sweeps: -0.65 deg of heading in 60 s
  // warm-started, +0.52 cold). Created leaves first, the root link's body last (SweepOrder::Trunk),
  // the search starts at the trunk and every leg's chain is swept alike, trunk to foot (-0.11 and
  // -0.19 deg; docs/physics.md).
  const bool trunkLast = world_.params().sweep_order == SweepOrder::Trunk;
  for (size_t k = 0; k < bodies_.size(); ++k) {
    bodies_[trunkLast ? bodies_.size() - 1 - k : k].id = dBodyCreate(world_.id());
  }
  for (size_t bi = 0; bi < bodies_.size(); ++bi) {
    Body& b = bodies_[bi];
    const Eigen::Isometry3d rootInv = p0[b.root_link].inverse();
    double m = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    std::vector<std::pair<int, Eigen::Isometry3d>> members;
    for (size_t l = 0; l < nl; ++l) {
      if (link_body_[l] != static_cast<int>(bi)) continue;
      const Eigen::Isometry3d t = rootInv * p0[l];
      members.push_back({static_cast<int>(l), t});
      m += desc_.links[l].mass;
      com += desc_.links[l].mass * (t * desc_.links[l].com);
    }
    com /= m;
    // Parallel-axis theorem, in the root link's axes about the combined COM.
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (const auto& [l, t] : members) {
      const LinkSpec& ls = desc_.links[l];
      const Eigen::Vector3d d = t * ls.com - com;
      inertia += t.linear() * ls.inertia * t.linear().transpose() +
                 ls.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    Eigen::Isometry3d comShift = Eigen::Isometry3d::Identity();
    comShift.translation() = -com;
    for (auto& [l, t] : members) {
      link_in_body_[l] = comShift * t;
      b.links.push_back({l, link_in_body_[l]});
    }
    // ODE wants the centre of mass at the body origin: the body frame is the root link frame
    // moved to the combined COM, and every geometry and link is offset by -com.
    dMass mass;
    dMassSetParameters(&mass, m, 0, 0, 0, inertia(0, 0), inertia(1, 1), inertia(2, 2),
                       inertia(0, 1), inertia(0, 2), inertia(1, 2));
    if (!dMassCheck(&mass)) {
      throw InputError(desc_.urdf_file, 0,
                       "link '" + desc_.links[b.root_link].name + "': invalid combined mass");
    }
    dBodySetMass(b.id, &mass);
    Eigen::Isometry3d comT = Eigen::Isometry3d::Identity();
    comT.translation() = com;
    setBodyPose(b.id, p0[b.root_link] * comT);
    world_.registerBody(b.id);
    total_mass_ += m;
  }

  // Collision geometries.
  std::vector<int> foot_of_link(nl, -1);
  for (size_t i = 0; i < desc_.legs.size(); ++i) foot_of_link[desc_.legs[i].foot_link] = (int)i;
  for (size_t l = 0; l < nl; ++l) {
    for (const CollisionSpec& cs : desc_.links[l].collisions) {
      dGeomID g = nullptr;
      switch (cs.kind) {
        case CollisionKind::Box:
          g = dCreateBox(world_.robotSpace(), cs.size.x(), cs.size.y(), cs.size.z());
          break;
        case CollisionKind::Sphere:
          g = dCreateSphere(world_.robotSpace(), cs.size.x());
          break;
        case CollisionKind::Cylinder:
          g = dCreateCylinder(world_.robotSpace(), cs.size.x(), cs.size.y());
          break;
        case CollisionKind::Capsule:
          g = dCreateCapsule(world_.robotSpace(), cs.size.x(), cs.size.y());
          break;
        case CollisionKind::Mesh:
          g = cs.convex ? world_.createConvex(world_.robotSpace(), cs.mesh)
                        : dCreateTriMesh(world_.robotSpace(), world_.triMeshData(cs.mesh), nullptr,
                                         nullptr, nullptr);
          break;
      }
      const int bi = link_body_[l];
      dGeomSetBody(g, bodies_[bi].id);
      const Eigen::Isometry3d off = link_in_body_[l] * cs.origin;
      dGeomSetOffsetPosition(g, off.translation().x(), off.translation().y(),
                             off.translation().z());
      const Eigen::Quaterniond q(off.linear());
      const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
      dGeomSetOffsetQuaternion(g, dq);
      GeomInfo info;
      info.owner = GeomOwner::Robot;
      info.robot = index_;
      info.body = bi;
      info.foot = foot_of_link[l];
      const ContactSpec& c = info.foot >= 0 ? desc_.foot_contact : desc_.body_contact;
      info.surface.mu = c.mu;
      info.surface.softness = {c.stiffness, c.damping};
      world_.registerGeom(g, info);
      geoms_.push_back({g, bi, static_cast<int>(l), cs,
                        cs.kind == CollisionKind::Mesh
                            ? std::make_shared<const std::string>(cs.mesh_file)
                            : nullptr});
    }
  }
  buildVisuals();

  // Driven joints become hinges. ODE measures a hinge angle as body1 relative to body2, so the
  // child is body1: then the ODE angle and rate are the URDF joint angle and rate. The zero
  // angle is the configuration at the time the axis is set: q = 0 here.
  servos_.reserve(desc_.actuated.size());
  for (int j : desc_.actuated) {
    const JointSpec& js = desc_.joints[j];
    Servo s;
    s.joint = j;
    s.body1 = link_body_[js.child_link];
    s.body2 = link_body_[js.parent_link];
    s.id = dJointCreateHinge(world_.id(), nullptr);
    dJointAttach(s.id, bodies_[s.body1].id, bodies_[s.body2].id);
    const Eigen::Isometry3d jf = p0[js.parent_link] * js.origin;
    const Eigen::Vector3d axis = jf.linear() * js.axis;
    dJointSetHingeAnchor(s.id, jf.translation().x(), jf.translation().y(), jf.translation().z());
    dJointSetHingeAxis(s.id, axis.x(), axis.y(), axis.z());
    if (js.kind == JointKind::Revolute) {
      dJointSetHingeParam(s.id, dParamLoStop, js.lower);
      dJointSetHingeParam(s.id, dParamHiStop, js.upper);
    }
    dJointSetHingeParam(s.id, dParamFMax, js.effort);
    // The motor row is a velocity constraint: its CFM is 1 / damping of the velocity loop
    // (N m s/rad), the same at every step, unlike the position rows' (see World).
    dJointSetHingeParam(s.id, dParamCFM, 1.0 / world_.params().servo_damping);
    servos_.push_back(s);
  }
  for (auto& s : servos_) dJointSetFeedback(s.id, &s.feedback);

  const size_t na = desc_.actuated.size();
  drive_limits_.speed.assign(na, 0);
  drive_limits_.torque.assign(na, 0);
  sensors_.joint_position.assign(na, 0.0);
  sensors_.joint_velocity.assign(na, 0.0);
  sensors_.joint_torque.assign(na, 0.0);
  sensors_.foot_force.assign(desc_.legs.size(), Eigen::Vector3d::Zero());
  setPose(Eigen::Isometry3d::Identity(), desc_.stand_pose);
}

void Robot::buildVisuals() {
  const size_t nl = desc_.links.size();
  link_drawn_by_visuals_.assign(nl, false);
  for (size_t l = 0; l < nl; ++l) {
    const auto& vis = desc_.links[l].visuals;
    const bool hasMesh = std::any_of(
        vis.begin(), vis.end(), [](const VisualSpec& v) { return v.kind == VisualKind::Mesh; });
    if (!hasMesh) continue;
    link_drawn_by_visuals_[l] = true;
    for (const VisualSpec& v : vis) {
      Visual out;
      out.body = link_body_[l];
      out.in_body = link_in_body_[l] * v.origin;
      Shape& s = out.shape;
      s.size = v.size;
      s.body = out.body;
      switch (v.kind) {
        case VisualKind::Box:
          s.kind = ShapeKind::Box;
          break;
        case VisualKind::Sphere:
          s.kind = ShapeKind::Sphere;
          break;
        case VisualKind::Cylinder:
          s.kind = ShapeKind::Cylinder;
          break;
        case VisualKind::Capsule:
          s.kind = ShapeKind::Capsule;
          break;
        case VisualKind::Mesh:
          s.kind = ShapeKind::Mesh;
          s.mesh_file = std::make_shared<const std::string>(v.mesh_file);
          s.mesh_scale = v.mesh_scale;
          s.mesh_colored = v.rgba.has_value();
          break;
      }
      if (v.rgba) s.color = {(*v.rgba)[0], (*v.rgba)[1], (*v.rgba)[2], (*v.rgba)[3]};
      visuals_.push_back(std::move(out));
    }
  }
}

void Robot::setPose(const Eigen::Isometry3d& base, const std::vector<double>& q) {
  if (q.size() != desc_.actuated.size()) {
    throw std::invalid_argument("Robot::setPose: wrong number of joint angles");
  }
  const std::vector<Eigen::Isometry3d> p = desc_.linkPoses(q);
  for (const Body& b : bodies_) {
    setBodyPose(b.id, base * p[b.root_link] * link_in_body_[b.root_link].inverse());
  }
  setJointTargets(q);
  have_prev_velocity_ = false;
  // The last step's constraint forces belong to the old pose.
  for (Servo& sv : servos_) {
    sv.warm_force.setZero();
    sv.warm_torque.setZero();
    sv.warm_drive = 0.0;
  }
}

void Robot::placeStanding(double x, double y, double yaw_rad,
                          const std::function<double(double, double)>& heightAt, double clearance) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  base.translation() = Eigen::Vector3d(x, y, 0.0);
  // Lowest point of each foot geometry in the stand pose, relative to a base at z = 0.
  const std::vector<Eigen::Isometry3d> p = desc_.linkPoses(desc_.stand_pose);
  double z = -1e9;
  for (const LegSpec& leg : desc_.legs) {
    for (const CollisionSpec& cs : desc_.links[leg.foot_link].collisions) {
      const Eigen::Isometry3d g = base * p[leg.foot_link] * cs.origin;
      const double bottom = g.translation().z() - cs.size.x();  // spheres and capsule ends
      const double ground = heightAt(g.translation().x(), g.translation().y());
      z = std::max(z, ground - bottom);
    }
  }
  base.translation().z() = z + clearance;
  setPose(base, desc_.stand_pose);
}

void Robot::setJointTargets(const std::vector<double>& q) {
  targets_.resize(desc_.actuated.size());
  for (size_t i = 0; i < targets_.size() && i < q.size(); ++i) {
    const JointSpec& js = desc_.joints[desc_.actuated[i]];
    const double v = std::isfinite(q[i]) ? q[i] : targets_[i];
    targets_[i] = js.kind == JointKind::Revolute ? std::clamp(v, js.lower, js.upper) : v;
  }
}

void Robot::applyServos() {
  // The drive's position loop is the first-order lag dq/dt = g (q* - q), g = position_gain. The
  // velocity command that closes the fraction 1 - exp(-g h) of the error over a step h samples
  // it exactly, whatever the step; forward Euler (g (q* - q)) would close g h of it, a decay
  // rate -ln(1 - g h) / h that grows with the step.
  const double h = world_.params().step_s;
  const double gain = -std::expm1(-desc_.servo.position_gain * h) / h;
  for (size_t i = 0; i < servos_.size(); ++i) {
    const Servo& s = servos_[i];
    const JointSpec& js = desc_.joints[s.joint];
    double err = targets_[i] - dJointGetHingeAngle(s.id);
    if (js.kind == JointKind::Continuous) err = wrapAngle(err);
    // Position servo of a real drive: proportional velocity command, limited to the drive's
    // speed, realised by ODE's motor with the drive's torque as the force limit.
    const double vel = std::clamp(gain * err, -js.velocity, js.velocity);
    if (vel != gain * err) ++drive_limits_.speed[i];
    // Warm start of the motor row (see applyWarmStart): the drive's last torque tw is applied
    // as an external torque and the row solves for the rest. Its bounds +-FMax then hold the
    // rest, so FMax becomes effort - |tw| (|tw| at most half the effort): the sum never exceeds
    // the drive's torque, and a step can still swing it by at least half the effort. ODE's soft
    // motor row gives rate = vel - CFM tau for the row's torque tau; with tw outside the row,
    // vel - CFM tw keeps the velocity loop's damping on the whole torque. Near a stop the
    // reported axial torque is partly the stop's, which is not the drive's to carry over.
    double tw = 0.0;
    if (world_.params().warm_start) {
      const double q = dJointGetHingeAngle(s.id);
      const bool nearStop = js.kind == JointKind::Revolute &&
                            (q < js.lower + kWarmStopMargin || q > js.upper - kWarmStopMargin);
      if (!nearStop) tw = std::clamp(s.warm_drive, -0.5 * js.effort, 0.5 * js.effort);
      dJointSetHingeParam(s.id, dParamFMax, js.effort - std::fabs(tw));
      if (tw != 0.0) dJointAddHingeTorque(s.id, tw);
    }
    dJointSetHingeParam(s.id, dParamVel, vel - tw / world_.params().servo_damping);
    servos_[i].warm_drive_applied = tw;
    if (js.damping > 0.0 || js.friction > 0.0) {
      const double rate = dJointGetHingeAngleRate(s.id);
      const double tau = -js.damping * rate - js.friction * std::tanh(rate / 0.01);
      dJointAddHingeTorque(s.id, tau);
    }
  }
  if (world_.params().warm_start) applyWarmStart();
}

void Robot::applyWarmStart() {
  // Quickstep's sweeps start every step from zero constraint forces (ODE is built without
  // WARM_STARTING), so at a fixed number of sweeps the load the legs carry is never fully
  // built up. A hinge's three anchor rows and two rows normal to its axis are unbounded: their
  // last wrench, applied as an external wrench on both bodies, shifts the solution by exactly
  // that much, so the sweeps solve for the change alone (the converged solution is the same up
  // to the rows' CFM, 1e-6 of the diagonal). The motor row is warm-started in applyServos;
  // the stop rows (one-sided) and the contacts (normal force >= 0) keep starting from zero.
  for (const Servo& s : servos_) {
    if (s.warm_force.isZero() && s.warm_torque.isZero()) continue;
    dVector3 a1, a2;
    dJointGetHingeAnchor(s.id, a1);
    dJointGetHingeAnchor2(s.id, a2);
    const dBodyID b1 = bodies_[s.body1].id, b2 = bodies_[s.body2].id;
    const Eigen::Vector3d& f = s.warm_force;
    const Eigen::Vector3d& t = s.warm_torque;
    dBodyAddForceAtPos(b1, f.x(), f.y(), f.z(), a1[0], a1[1], a1[2]);
    dBodyAddTorque(b1, t.x(), t.y(), t.z());
    dBodyAddForceAtPos(b2, -f.x(), -f.y(), -f.z(), a2[0], a2[1], a2[2]);
    dBodyAddTorque(b2, -t.x(), -t.y(), -t.z());
  }
}

double Robot::noise(double sigma) {
  return sigma > 0.0 ? sigma * normal_(rng_) : 0.0;
}

double Robot::lastStepWrench(size_t i, Eigen::Vector3d* torque, Eigen::Vector3d* axis) const {
  const Servo& s = servos_[i];
  // Drive torque: the joint's torque on the child about its axis, without the moment of the
  // joint's constraint force (ODE reports the torque about the child's COM).
  dVector3 anchor, ax;
  dJointGetHingeAnchor(s.id, anchor);
  dJointGetHingeAxis(s.id, ax);
  const Eigen::Vector3d r = vec(anchor) - vec(dBodyGetPosition(bodies_[s.body1].id));
  *axis = vec(ax);
  // With the warm start the feedback is the sweeps' change: the wrench is the sum.
  *torque = s.warm_torque + vec(s.feedback.t1) - r.cross(vec(s.feedback.f1));
  return axis->dot(*torque) + s.warm_drive_applied;
}

void Robot::carryOver(size_t i, const Eigen::Vector3d& t, const Eigen::Vector3d& ax, double tau) {
  Servo& w = servos_[i];
  w.warm_force += vec(w.feedback.f1);
  w.warm_torque = t - ax.dot(t) * ax;
  w.warm_drive = tau;
}

void Robot::carryWarmStart() {
  if (!world_.params().warm_start) return;
  for (size_t i = 0; i < servos_.size(); ++i) {
    Eigen::Vector3d t, ax;
    const double tau = lastStepWrench(i, &t, &ax);
    carryOver(i, t, ax, tau);
  }
}

void Robot::updateSensors(const World& world) {
  const SensorNoiseSpec& n = desc_.noise;
  sensors_.time_s = world.time();
  for (size_t i = 0; i < servos_.size(); ++i) {
    const Servo& s = servos_[i];
    sensors_.joint_position[i] = dJointGetHingeAngle(s.id) + noise(n.joint_position_rad);
    sensors_.joint_velocity[i] = dJointGetHingeAngleRate(s.id) + noise(n.joint_velocity_rad_s);
    Eigen::Vector3d t, ax;
    const double tau = lastStepWrench(i, &t, &ax);
    if (world.params().warm_start) carryOver(i, t, ax, tau);
    if (std::fabs(tau) >= 0.99 * desc_.joints[s.joint].effort) ++drive_limits_.torque[i];
    sensors_.joint_torque[i] = tau + noise(n.joint_torque_nm);
  }
  ++drive_limits_.steps;
  const dBodyID base = bodies_[0].id;
  const Eigen::Quaterniond q(dBodyGetQuaternion(base)[0], dBodyGetQuaternion(base)[1],
                             dBodyGetQuaternion(base)[2], dBodyGetQuaternion(base)[3]);
  const Eigen::Matrix3d rt = q.toRotationMatrix().transpose();
  for (auto& f : sensors_.foot_force) f.setZero();
  contact_points_.clear();
  body_contact_ = false;
  leg_contact_ = false;
  for (const ContactRecord& c : world.contacts()) {
    if (c.robot != index_) continue;
    if (c.foot >= 0) {
      sensors_.foot_force[c.foot] += c.forceOnRobot();
      contact_points_.push_back(c.position);
    } else if (c.body == 0) {
      body_contact_ = true;
    } else {
      leg_contact_ = true;
    }
  }
  for (auto& f : sensors_.foot_force) {
    f = rt * f;
    if (n.foot_force_n > 0.0) {
      f += Eigen::Vector3d(noise(n.foot_force_n), noise(n.foot_force_n), noise(n.foot_force_n));
    }
  }
  // IMU at the base body's centre of mass.
  Eigen::Quaterniond qi = q;
  if (n.imu_orientation_deg > 0.0) {
    const double s = deg2rad(n.imu_orientation_deg);
    qi = q * Eigen::AngleAxisd(noise(s), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(noise(s), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(noise(s), Eigen::Vector3d::UnitX());
  }
  sensors_.imu.orientation = qi.normalized();
  const Eigen::Vector3d w = vec(dBodyGetAngularVel(base));
  const Eigen::Vector3d v = vec(dBodyGetLinearVel(base));
  sensors_.imu.angular_velocity =
      rt * w +
      Eigen::Vector3d(noise(n.imu_gyro_rad_s), noise(n.imu_gyro_rad_s), noise(n.imu_gyro_rad_s));
  sensors_.imu.delta_angle += sensors_.imu.angular_velocity * world.params().step_s;
  const Eigen::Vector3d a = have_prev_velocity_
                                ? Eigen::Vector3d((v - prev_base_velocity_) / world.params().step_s)
                                : Eigen::Vector3d::Zero();
  const Eigen::Vector3d accel_noise(noise(n.imu_accel_m_s2), noise(n.imu_accel_m_s2),
                                    noise(n.imu_accel_m_s2));
  sensors_.imu.linear_acceleration = rt * (a - world.params().gravity) + accel_noise;
  // A placement's jump in velocity is no motion (have_prev_velocity_ is false after it).
  if (have_prev_velocity_) {
    const double dt = world.params().step_s;
    sensors_.imu.delta_velocity +=
        (v - prev_base_velocity_) - world.params().gravity * dt + rt.transpose() * accel_noise * dt;
  }
  prev_base_velocity_ = v;
  have_prev_velocity_ = true;
}

Eigen::Isometry3d Robot::bodyPose(int b) const {
  const dBodyID id = bodies_[b].id;
  const dReal* p = dBodyGetPosition(id);
  const dReal* q = dBodyGetQuaternion(id);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return t;
}

BaseState Robot::groundTruth() const {
  BaseState s;
  const Eigen::Isometry3d t = bodyPose(0) * link_in_body_[0];
  s.position = t.translation();
  s.orientation = Eigen::Quaterniond(t.linear());
  dVector3 v;
  dBodyGetPointVel(bodies_[0].id, s.position.x(), s.position.y(), s.position.z(), v);
  s.linear_velocity = vec(v);
  s.angular_velocity = vec(dBodyGetAngularVel(bodies_[0].id));
  return s;
}

std::vector<double> Robot::trueJointPositions() const {
  std::vector<double> q(servos_.size());
  for (size_t i = 0; i < servos_.size(); ++i) q[i] = dJointGetHingeAngle(servos_[i].id);
  return q;
}

void Robot::appendShapes(std::vector<Shape>& out) const {
  for (const Geom& g : geoms_) {
    if (link_drawn_by_visuals_[g.link]) continue;
    Shape s;
    switch (g.spec.kind) {
      case CollisionKind::Box:
        s.kind = ShapeKind::Box;
        break;
      case CollisionKind::Sphere:
        s.kind = ShapeKind::Sphere;
        break;
      case CollisionKind::Cylinder:
        s.kind = ShapeKind::Cylinder;
        break;
      case CollisionKind::Capsule:
        s.kind = ShapeKind::Capsule;
        break;
      case CollisionKind::Mesh:
        s.kind = ShapeKind::Mesh;
        s.mesh_file = g.mesh_file;
        s.mesh_scale = g.spec.mesh_scale;
        break;
    }
    s.size = g.spec.size;
    const dReal* p = dGeomGetPosition(g.id);
    dQuaternion q;
    dGeomGetQuaternion(g.id, q);
    s.position = Eigen::Vector3d(p[0], p[1], p[2]);
    s.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    s.color = {g.spec.rgba[0], g.spec.rgba[1], g.spec.rgba[2], g.spec.rgba[3]};
    s.body = g.body;
    out.push_back(std::move(s));
  }
  for (const Visual& v : visuals_) {
    Shape s = v.shape;
    const Eigen::Isometry3d t = bodyPose(v.body) * v.in_body;
    s.position = t.translation();
    s.orientation = Eigen::Quaterniond(t.linear());
    out.push_back(std::move(s));
  }
}

}  // namespace ebba::sim
