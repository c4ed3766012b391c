#include "sim/world.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

namespace ebba::sim {

void ensureOdeInitialized() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  // Each thread that uses ODE needs its collision data; the call is idempotent per thread.
  dAllocateODEDataForThread(dAllocateMaskAll);
}

Eigen::Vector3d ContactRecord::forceOnRobot() const {
  if (!feedback) return Eigen::Vector3d::Zero();
  const dReal* f = robot_is_body1 ? feedback->f1 : feedback->f2;
  return {f[0], f[1], f[2]};
}

bool warmStartAllowed(const PhysicsParams& p) {
  return !p.warm_start || p.servo_damping <= kWarmStartMaxServoDamping;
}

PhysicsParams applyPhysicsSpec(PhysicsParams p, const PhysicsSpec& s) {
  if (s.step_s) p.step_s = *s.step_s;
  if (s.iterations) p.iterations = *s.iterations;
  if (s.stepper) p.stepper = *s.stepper == "exact" ? Stepper::Exact : Stepper::QuickStep;
  if (s.servo_damping) p.servo_damping = *s.servo_damping;
  if (s.sor) p.sor_w = *s.sor;
  if (s.warm_start) p.warm_start = *s.warm_start;
  if (s.sweep_order)
    p.sweep_order = *s.sweep_order == "trunk" ? SweepOrder::Trunk : SweepOrder::Creation;
  return p;
}

PhysicsParams robotPhysics(const RobotDescription& robot) {
  // loadRobotDescription refused a section whose warm start lacks the compliant loop.
  return applyPhysicsSpec(PhysicsParams{}, robot.physics);
}

World::World(const PhysicsParams& params) : params_(params) {
  if (!warmStartAllowed(params_)) {
    throw std::invalid_argument("World: the warm start needs a servo damping of at most " +
                                std::to_string(kWarmStartMaxServoDamping) + " N m s/rad");
  }
  ensureOdeInitialized();
  // Quickstep reorders constraints with ODE's global random generator: reseed it so that the
  // same inputs give bit-identical results whatever ran before in this process.
  dRandSetSeed(0);
  world_ = dWorldCreate();
  dWorldSetGravity(world_, params_.gravity.x(), params_.gravity.y(), params_.gravity.z());
  // Joints created later copy these for their stops; hinge rows read them at every step.
  dWorldSetERP(world_, params_.joint.erp(params_.step_s));
  dWorldSetCFM(world_, params_.joint.cfm(params_.step_s));
  dWorldSetQuickStepNumIterations(world_, params_.iterations);
  dWorldSetQuickStepW(world_, params_.sor_w);
  dWorldSetContactSurfaceLayer(world_, 0.0005);
  dWorldSetContactMaxCorrectingVel(world_, 1.0);
  dWorldSetAutoDisableFlag(world_, 0);
  terrain_space_ = dHashSpaceCreate(nullptr);
  dHashSpaceSetLevels(terrain_space_, -3, 4);
  robot_space_ = dSimpleSpaceCreate(nullptr);
  contact_group_ = dJointGroupCreate(0);
  scratch_.resize(static_cast<size_t>(std::max(1, params_.max_contacts)));
}

World::~World() {
  dJointGroupDestroy(contact_group_);
  // Destroying a space with cleanup on destroys its geometries too.
  dSpaceDestroy(robot_space_);
  dSpaceDestroy(terrain_space_);
  for (const TriMesh& t : trimeshes_) dGeomTriMeshDataDestroy(t.data);
  dWorldDestroy(world_);
}

dGeomID World::createConvex(dSpaceID space, const std::shared_ptr<const TriangleMesh>& hull) {
  const Convex* c = nullptr;
  for (const Convex& x : convexes_) {
    if (x.mesh == hull) c = &x;
  }
  if (!c) {
    Convex& n = convexes_.emplace_back();
    n.mesh = hull;
    for (const auto& v : hull->vertices) n.points.insert(n.points.end(), {v.x(), v.y(), v.z()});
    for (const auto& t : hull->triangles) {
      const Eigen::Vector3d& p0 = hull->vertices[t[0]];
      const Eigen::Vector3d nrm =
          (hull->vertices[t[1]] - p0).cross(hull->vertices[t[2]] - p0).normalized();
      n.planes.insert(n.planes.end(), {nrm.x(), nrm.y(), nrm.z(), nrm.dot(p0)});
      n.polygons.insert(n.polygons.end(),
                        {3u, static_cast<unsigned>(t[0]), static_cast<unsigned>(t[1]),
                         static_cast<unsigned>(t[2])});
    }
    c = &n;
  }
  return dCreateConvex(space, c->planes.data(), static_cast<unsigned>(hull->triangles.size()),
                       c->points.data(), static_cast<unsigned>(hull->vertices.size()),
                       c->polygons.data());
}

dTriMeshDataID World::triMeshData(const std::shared_ptr<const TriangleMesh>& mesh) {
  for (const TriMesh& t : trimeshes_) {
    if (t.mesh == mesh) return t.data;
  }
  TriMesh& t = trimeshes_.emplace_back();
  t.mesh = mesh;
  t.vertices.reserve(3 * mesh->vertices.size());
  for (const auto& v : mesh->vertices) t.vertices.insert(t.vertices.end(), {v.x(), v.y(), v.z()});
  t.indices.reserve(3 * mesh->triangles.size());
  for (const auto& tri : mesh->triangles) {
    for (int i : tri) t.indices.push_back(static_cast<dTriIndex>(i));
  }
  t.data = dGeomTriMeshDataCreate();
  dGeomTriMeshDataBuildDouble(t.data, t.vertices.data(), 3 * sizeof(double),
                              static_cast<int>(mesh->vertices.size()), t.indices.data(),
                              static_cast<int>(t.indices.size()), 3 * sizeof(dTriIndex));
  return t.data;
}

void World::registerGeom(dGeomID geom, const GeomInfo& info) {
  geom_infos_.push_back(info);
  dGeomSetData(geom, &geom_infos_.back());
}

void World::nearCallback(void* data, dGeomID a, dGeomID b) {
  static_cast<World*>(data)->collide(a, b, true);
}

void World::nearCallbackBare(void* data, dGeomID a, dGeomID b) {
  static_cast<World*>(data)->collide(a, b, false);
}

void World::collide(dGeomID a, dGeomID b, bool record) {
  const int n =
      dCollide(a, b, static_cast<int>(scratch_.size()), scratch_.data(), sizeof(dContactGeom));
  if (n <= 0) return;
  const auto* ia = static_cast<const GeomInfo*>(dGeomGetData(a));
  const auto* ib = static_cast<const GeomInfo*>(dGeomGetData(b));
  static const GeomInfo kDefault;
  if (!ia) ia = &kDefault;
  if (!ib) ib = &kDefault;
  dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  if (!ba && !bb) return;

  dContact c{};
  c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
  c.surface.mu = std::min(ia->surface.mu, ib->surface.mu);
  double erp = 0.0, cfm = 0.0;
  contactErpCfm(ia->surface, ib->surface, erp, cfm);
  c.surface.soft_erp = erp;
  c.surface.soft_cfm = cfm;
  const double bounce = std::max(ia->surface.bounce, ib->surface.bounce);
  if (bounce > 0.0) {
    c.surface.mode |= dContactBounce;
    c.surface.bounce = bounce;
    c.surface.bounce_vel = 0.05;
  }
  const bool aIsRobot = ia->owner == GeomOwner::Robot;
  const GeomInfo* robot = aIsRobot ? ia : ib;
  for (int i = 0; i < n; ++i) {
    c.geom = scratch_[i];
    dJointID j = dJointCreateContact(world_, contact_group_, &c);
    dJointAttach(j, ba, bb);
    if (!record) continue;
    feedback_pool_.emplace_back();
    dJointFeedback* fb = &feedback_pool_.back();
    dJointSetFeedback(j, fb);
    ContactRecord r;
    r.robot = robot->robot;
    r.body = robot->body;
    r.foot = robot->foot;
    r.position = {scratch_[i].pos[0], scratch_[i].pos[1], scratch_[i].pos[2]};
    // ODE's normal points into geometry a (o1); we want it to point into the robot.
    Eigen::Vector3d nrm(scratch_[i].normal[0], scratch_[i].normal[1], scratch_[i].normal[2]);
    r.normal = aIsRobot ? nrm : -nrm;
    r.depth = scratch_[i].depth;
    r.feedback = fb;
    r.robot_is_body1 = aIsRobot;
    last_max_penetration_ = std::max(last_max_penetration_, r.depth);
    contacts_.push_back(r);
  }
}

void World::contactErpCfm(const SurfaceParams& a, const SurfaceParams& b, double& erp,
                          double& cfm) const {
  const Softness s{std::min(a.softness.stiffness, b.softness.stiffness),
                   std::min(a.softness.damping, b.softness.damping)};
  erp = s.erp(params_.step_s);
  cfm = s.cfm(params_.step_s);
}

void World::integrate() {
  if (params_.stepper == Stepper::Exact) {
    dWorldStep(world_, params_.step_s);
  } else {
    dWorldQuickStep(world_, params_.step_s);
  }
}

bool World::checkBodies() const {
  for (dBodyID b : bodies_) {
    const dReal* p = dBodyGetPosition(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(p[i]) || !std::isfinite(v[i]) || !std::isfinite(w[i])) return false;
    }
    if (std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) > params_.max_linear_speed) return false;
    if (std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) > params_.max_angular_speed)
      return false;
  }
  return true;
}

bool World::step() {
  contacts_.clear();
  feedback_pool_.clear();
  last_max_penetration_ = 0.0;
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space_), reinterpret_cast<dGeomID>(terrain_space_),
                 this, &World::nearCallback);
  integrate();
  dJointGroupEmpty(contact_group_);
  // Note: feedback stays valid after emptying the group; ODE wrote it during the step.
  time_ += params_.step_s;
  ++steps_;
  if (!diverged_ && !checkBodies()) diverged_ = true;
  return !diverged_;
}

void World::stepBare() {
  dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space_), reinterpret_cast<dGeomID>(terrain_space_),
                 this, &World::nearCallbackBare);
  integrate();
  dJointGroupEmpty(contact_group_);
  time_ += params_.step_s;
  ++steps_;
}

}  // namespace ebba::sim
