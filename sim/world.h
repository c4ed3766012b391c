// World: an ODE world with a fixed step, quickstep, and per-geometry contact parameters.
// Owns the collision spaces (static terrain, robots) and the contact handling; terrain and
// robots register their geometries here and get contact feedback back after each step.
#pragma once

#include <ode/ode.h>

#include <Eigen/Core>
#include <deque>
#include <vector>

namespace ebba::sim {

struct PhysicsParams {
  double step_s = 0.001;  // fixed physics step
  int iterations = 40;    // quickstep iterations
  double erp = 0.2;       // global error reduction
  double cfm = 1e-6;      // global constraint force mixing
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  int max_contacts = 4;  // contact points per geometry pair
  // Divergence guard: a body faster than these is treated as exploded physics.
  double max_linear_speed = 50.0;    // m/s
  double max_angular_speed = 500.0;  // rad/s
};

// Contact parameters of one geometry; a contact uses the smaller friction and the softer
// (larger cfm, smaller erp) of the two geometries involved.
struct SurfaceParams {
  double mu = 1.0;
  double soft_erp = 0.2;
  double soft_cfm = 1e-5;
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
  // Bodies the divergence guard watches.
  void registerBody(dBodyID body) { bodies_.push_back(body); }

  // One physics step: collide, integrate, record contacts. Returns false if the step diverged
  // (NaN or speeds beyond the guard); then diverged() stays true.
  bool step();
  // The same step without the bookkeeping EBBA adds (contact records, divergence check):
  // the bare ODE baseline for benchmarks.
  void stepBare();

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

  PhysicsParams params_;
  dWorldID world_ = nullptr;
  dSpaceID root_space_ = nullptr;
  dSpaceID terrain_space_ = nullptr;
  dSpaceID robot_space_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::deque<GeomInfo> geom_infos_;           // stable addresses for dGeomSetData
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
