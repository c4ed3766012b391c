#include <gtest/gtest.h>

#include <cmath>

#include "sim/world.h"

using namespace ebba::sim;

// A box dropped on the ground plane comes to rest with its bottom face on the plane.
TEST(World, DroppedBoxRestsOnPlane) {
  World world;
  dGeomID plane = dCreatePlane(world.terrainSpace(), 0, 0, 1, 0);
  world.registerGeom(plane, GeomInfo{});
  dBodyID body = dBodyCreate(world.id());
  dMass m;
  dMassSetBoxTotal(&m, 2.0, 0.2, 0.3, 0.1);
  dBodySetMass(body, &m);
  dBodySetPosition(body, 0, 0, 0.5);
  dGeomID box = dCreateBox(world.robotSpace(), 0.2, 0.3, 0.1);
  dGeomSetBody(box, body);
  GeomInfo info;
  info.owner = GeomOwner::Robot;
  info.robot = 0;
  info.body = 0;
  world.registerGeom(box, info);
  world.registerBody(body);
  for (int i = 0; i < 3000; ++i) ASSERT_TRUE(world.step());
  const dReal* p = dBodyGetPosition(body);
  EXPECT_NEAR(p[2], 0.05, 2e-3);  // half the height, within the contact softness
  EXPECT_NEAR(p[0], 0.0, 1e-6);
  const dReal* v = dBodyGetLinearVel(body);
  EXPECT_NEAR(v[2], 0.0, 1e-3);
  // The contact forces carry the weight.
  double fz = 0.0;
  for (const auto& c : world.contacts()) fz += c.forceOnRobot().z();
  EXPECT_NEAR(fz, 2.0 * 9.81, 0.05 * 2.0 * 9.81);
  EXPECT_FALSE(world.diverged());
}

// ODE manual: ERP = h k / (h k + c), CFM = 1 / (h k + c). The defaults give ODE's values at
// 1 ms (the tuning step) and keep the spring-damper, not the per-step numbers, at other steps.
TEST(World, SoftnessGivesErpAndCfmOfTheStep) {
  const Softness contact = SurfaceParams{}.softness;
  EXPECT_NEAR(contact.erp(0.001), 0.2, 1e-12);
  EXPECT_NEAR(contact.cfm(0.001), 1e-5, 1e-17);
  const Softness joint = PhysicsParams{}.joint;
  EXPECT_NEAR(joint.erp(0.001), 0.2, 1e-12);
  EXPECT_NEAR(joint.cfm(0.001), 1e-6, 1e-18);
  // Half the step: the same spring (k = ERP / (h CFM)) and damper (c = (1 - ERP) / CFM).
  const double h = 0.0005, erp = contact.erp(h), cfm = contact.cfm(h);
  EXPECT_NEAR(erp / (h * cfm), 2e7, 1e-3);
  EXPECT_NEAR((1.0 - erp) / cfm, 8e4, 1e-6);
  EXPECT_LT(erp, 0.2);
  // A contact takes the softer of the two surfaces.
  PhysicsParams p;
  p.step_s = 0.002;
  World w(p);
  SurfaceParams soft, hard;
  soft.softness = {1e5, 1e3};
  double e1 = 0, c1 = 0, e2 = 0, c2 = 0;
  w.contactErpCfm(soft, hard, e1, c1);
  w.contactErpCfm(hard, soft, e2, c2);
  EXPECT_DOUBLE_EQ(e1, soft.softness.erp(0.002));
  EXPECT_DOUBLE_EQ(c1, soft.softness.cfm(0.002));
  EXPECT_DOUBLE_EQ(e1, e2);
  EXPECT_DOUBLE_EQ(c1, c2);
}

// The static sinkage of a box on the ground is the weight over the contact stiffness, whatever
// the step (with the per-step ERP/CFM of old it scaled with the step), and the exact stepper
// agrees with quickstep.
TEST(World, RestingDepthIsTheSameAtEveryStep) {
  auto depth = [](double step, Stepper stepper) {
    PhysicsParams p;
    p.step_s = step;
    p.stepper = stepper;
    p.iterations = 100;
    World world(p);
    dGeomID plane = dCreatePlane(world.terrainSpace(), 0, 0, 1, 0);
    GeomInfo ground;
    ground.surface.softness = {1e5, 2e3};  // soft enough to sink measurably
    world.registerGeom(plane, ground);
    dBodyID body = dBodyCreate(world.id());
    dMass m;
    dMassSetSphereTotal(&m, 10.0, 0.05);
    dBodySetMass(body, &m);
    dBodySetPosition(body, 0, 0, 0.05);
    dGeomID sphere = dCreateSphere(world.robotSpace(), 0.05);
    dGeomSetBody(sphere, body);
    GeomInfo info;
    info.owner = GeomOwner::Robot;
    info.robot = 0;
    info.body = 0;
    info.surface.softness = {1e5, 2e3};
    world.registerGeom(sphere, info);
    world.registerBody(body);
    const int n = static_cast<int>(std::lround(1.0 / step));
    for (int i = 0; i < n; ++i) EXPECT_TRUE(world.step());
    return 0.05 - dBodyGetPosition(body)[2];
  };
  // Weight 98.1 N over 1e5 N/m: 0.98 mm, less ODE's surface layer (0.5 mm), within which a
  // contact does not push back.
  const double expected = 10.0 * 9.81 / 1e5 + 0.0005;
  for (const double step : {0.0005, 0.001, 0.002}) {
    EXPECT_NEAR(depth(step, Stepper::QuickStep), expected, 2e-5) << step;
    EXPECT_NEAR(depth(step, Stepper::Exact), expected, 2e-5) << step;
  }
}

TEST(World, ExplodingBodyIsReportedAsDiverged) {
  World world;
  dBodyID body = dBodyCreate(world.id());
  dMass m;
  dMassSetSphereTotal(&m, 1.0, 0.1);
  dBodySetMass(body, &m);
  world.registerBody(body);
  dBodySetLinearVel(body, 1e4, 0, 0);
  EXPECT_FALSE(world.step());
  EXPECT_TRUE(world.diverged());
}
