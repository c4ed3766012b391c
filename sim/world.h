// World: an ODE world with a fixed step, quickstep (or the exact LCP stepper as a reference),
// and per-geometry contact parameters. Owns the collision spaces (static terrain, robots) and
// the contact handling; terrain and robots register their geometries here and get contact
// feedback back after each step. Every softness is physical (stiffness and damping) and turned
// into ODE's per-step ERP and CFM for the step in use, so that a smaller step converges.
#pragma once

#include <ode/ode.h>

#include <Eigen/Core>
#include <deque>
#include <memory>
#include <vector>

#include "core/mesh_file.h"
#include "core/robot_description.h"

namespace ebba::sim {

// A constraint's softness as an implicit spring-damper (ODE manual, "Joint error and the ERP",
// "Soft constraint and CFM"): ERP = h k / (h k + c), CFM = 1 / (h k + c) for a step h.
struct Softness {
  double stiffness = 0.0;  // k: N/m (N m/rad for angular rows)
  double damping = 0.0;    // c: N s/m (N m s/rad)
  double erp(double h) const { return h * stiffness / (h * stiffness + damping); }
  double cfm(double h) const { return 1.0 / (h * stiffness + damping); }
};

enum class Stepper {
  QuickStep,  // iterative (dWorldQuickStep, `iterations` sweeps): the fast default
  Exact,      // direct LCP (dWorldStep): the converged reference of fidelity studies
};

// The stiffest velocity loop (N m s/rad) the warm start is measured stable with (robot.yaml's
// physics section is checked against the same value when it loads).
using ::ebba::kWarmStartMaxServoDamping;

// The order of the rows in quickstep's sweeps, which it keeps for its first eight sweeps (it
// shuffles them from the eighth on). ODE searches each island from the body created last and
// orders the rows as it finds them; a robot's bodies are created so that this body is:
enum class SweepOrder {
  Creation,  // the default: the last link's in the URDF's order (the shipped robots' last foot),
             // its leg first, foot to trunk, then the other legs trunk to foot (the order the
             // robots were tuned and the README's figures measured in)
  Trunk,     // the trunk's: every leg's chain alike, trunk to foot (see Robot::Robot)
};

struct PhysicsParams;
// True unless `p` asks for the warm start with a stiffer velocity loop than it is stable with.
bool warmStartAllowed(const PhysicsParams& p);

struct PhysicsParams {
  double step_s = 0.001;  // fixed physics step
  int iterations = 40;    // quickstep iterations
  double sor_w = 1.3;     // quickstep's successive over-relaxation factor (ODE's default)
  Stepper stepper = Stepper::QuickStep;
  // Softness of every joint constraint (hinge rows and joint stops). The values give ERP 0.2
  // and CFM 1e-6 at a 1 ms step, ODE's defaults that the robots were tuned with.
  Softness joint{2e8, 8e5};
  // The drives' velocity loop as a damper (N m s/rad): a servo's motor row is a velocity
  // constraint, whose CFM is 1 / damping at every step.
  double servo_damping = 1e6;
  // Warm start of the hinges' five position rows: the constraint wrench they applied in the
  // last step is applied again as an external wrench, so the solver's sweeps start from it and
  // solve for the change (see Robot::applyWarmStart). The bounded rows (motors, stops,
  // contacts) still start from zero. Needs the compliant velocity loop (servo_damping at most
  // kWarmStartMaxServoDamping): with stiffer motor rows the truncated sweeps, started from the
  // last step's torques, feed their error back from step to step (measured in docs/physics.md:
  // at 100 N m s/rad the hexapod's power doubles, at 1e6 it fails).
  bool warm_start = false;
  SweepOrder sweep_order = SweepOrder::Creation;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  int max_contacts = 4;  // contact points per geometry pair
  // Divergence guard: a body faster than these is treated as exploded physics.
  double max_linear_speed = 50.0;    // m/s
  double max_angular_speed = 500.0;  // rad/s
};

// The physics a robot is simulated at: PhysicsParams' defaults with the fields robot.yaml's
// `physics:` section gives (core PhysicsSpec, checked when it loads).
PhysicsParams robotPhysics(const RobotDescription& robot);
// `base` with the fields of `spec` that are given.
PhysicsParams applyPhysicsSpec(PhysicsParams base, const PhysicsSpec& spec);

// Contact parameters of one geometry; a contact uses the smaller friction and the smaller
// stiffness and damping of the two geometries involved. The default normal softness gives
// ERP 0.2 and CFM 1e-5 at a 1 ms step.
struct SurfaceParams {
  double mu = 1.0;
  Softness softness{2e7, 8e4};
  double bounce = 0.0;
};

enum class GeomOwner { Terrain, Robot };

// Stored as the ODE geometry's user data.
struct GeomInfo {
  GeomOwner owner = GeomOwner::Terrain;
  SurfaceParams surface;
  int robot = -1;  // index of the robot in the world
  int body = -1;   // body index inside the robot
  int foot = -1;   // foot index inside the robot, -1 if not a foot
};

// One contact joint of the last step with the force it applied (ODE feedback).
struct ContactRecord {
  int robot = -1, body = -1, foot = -1;  // the robot side of the contact (-1: none)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // pointing from terrain into the robot
  double depth = 0.0;
  dJointFeedback* feedback = nullptr;  // force on the robot body is feedback->f1 or f2
  bool robot_is_body1 = true;
  Eigen::Vector3d forceOnRobot() const;
};

class World {
 public:
  explicit World(const PhysicsParams& params = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  dWorldID id() const { return world_; }
  dSpaceID terrainSpace() const { return terrain_space_; }
  dSpaceID robotSpace() const { return robot_space_; }
  const PhysicsParams& params() const { return params_; }

  // Attach contact parameters and ownership to a geometry (the pointer stays valid).
  void registerGeom(dGeomID geom, const GeomInfo& info);
  // ODE's data of a triangle mesh for trimesh geometries. The World keeps it (and the arrays ODE
  // reads) until it is destroyed, after its geometries; the same mesh is registered once.
  dTriMeshDataID triMeshData(const std::shared_ptr<const TriangleMesh>& mesh);
  // An ODE convex geometry of the convex, closed, outward-oriented mesh (core's convexHull)
  // in `space`; the World keeps the planes, points and polygons ODE reads.
  dGeomID createConvex(dSpaceID space, const std::shared_ptr<const TriangleMesh>& hull);
  // Bodies the divergence guard watches.
  void registerBody(dBodyID body) { bodies_.push_back(body); }

  // One physics step: collide, integrate, record contacts. Returns false if the step diverged
  // (NaN or speeds beyond the guard); then diverged() stays true.
  bool step();
  // The same step without the bookkeeping EBBA adds (contact records, divergence check):
  // the bare ODE baseline for benchmarks.
  void stepBare();

  // The ERP and CFM of a contact between two surfaces at this world's step.
  void contactErpCfm(const SurfaceParams& a, const SurfaceParams& b, double& erp,
                     double& cfm) const;

  double time() const { return time_; }
  long long stepCount() const { return steps_; }
  bool diverged() const { return diverged_; }
  const std::vector<ContactRecord>& contacts() const { return contacts_; }
  double lastMaxPenetration() const { return last_max_penetration_; }

 private:
  static void nearCallback(void* data, dGeomID a, dGeomID b);
  static void nearCallbackBare(void* data, dGeomID a, dGeomID b);
  void collide(dGeomID a, dGeomID b, bool record);
  bool checkBodies() const;
  void integrate();

  PhysicsParams params_;
  dWorldID world_ = nullptr;
  dSpaceID root_space_ = nullptr;
  dSpaceID terrain_space_ = nullptr;
  dSpaceID robot_space_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::deque<GeomInfo> geom_infos_;  // stable addresses for dGeomSetData
  struct TriMesh {
    std::shared_ptr<const TriangleMesh> mesh;
    std::vector<double> vertices;  // x y z per vertex, as ODE reads them
    std::vector<dTriIndex> indices;
    dTriMeshDataID data = nullptr;
  };
  std::deque<TriMesh> trimeshes_;
  struct Convex {
    std::shared_ptr<const TriangleMesh> mesh;
    std::vector<dReal> planes, points;   // (nx, ny, nz, d) per face; x y z per vertex
    std::vector<unsigned int> polygons;  // 3, i, j, k per face
  };
  std::deque<Convex> convexes_;
  std::deque<dJointFeedback> feedback_pool_;  // one per contact of the current step (stable)
  std::vector<ContactRecord> contacts_;
  std::vector<dContactGeom> scratch_;
  double time_ = 0.0;
  long long steps_ = 0;
  bool diverged_ = false;
  double last_max_penetration_ = 0.0;
};

// ODE's global initialisation, done once per process.
void ensureOdeInitialized();

}  // namespace ebba::sim
