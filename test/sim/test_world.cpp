#include <gtest/gtest.h>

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
