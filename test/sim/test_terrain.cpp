// Terrain: heights of every element type against its declared geometry, the elevation sampler,
// collisions with the terrain, and the shipped tracks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/resources.h"
#include "sim/terrain.h"
#include "sim/track_elements.h"

using namespace ebba;
using namespace ebba::sim;

namespace {

const double kDeg = M_PI / 180.0;

TrackSpec inlineTrack(const std::string& elements, const std::string& name = "inline.yaml") {
  const std::string doc =
      "name: test\nstart: {x: 0, y: 0}\nbounds: {x: [-20, 20], y: [-20, 20]}\n"
      "path: [[0, 0], [1, 0]]\nelements:\n" +
      elements;
  return loadTrack(YamlNode::loadString(doc, name));
}

// Point at (u, v) in a frame at (x0, y0) rotated by yaw_deg.
Eigen::Vector2d at(double x0, double y0, double yaw_deg, double u, double v) {
  const double c = std::cos(yaw_deg * kDeg), s = std::sin(yaw_deg * kDeg);
  return {x0 + c * u - s * v, y0 + s * u + c * v};
}

}  // namespace

TEST(Terrain, EmptyTrackIsFlatGround) {
  World world;
  Terrain terrain(world, inlineTrack("  []\n"));
  EXPECT_EQ(terrain.geomCount(), 1u);
  EXPECT_NEAR(terrain.heightAt(0.0, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(terrain.heightAt(-7.3, 4.1), 0.0, 1e-9);
}

TEST(Terrain, BoxTopAndGroundAway) {
  World world;
  Terrain terrain(world, inlineTrack("  - {type: box, center: [2, 1, 0.1], size: [0.4, 0.6, 0.2]}\n"
                                     "  - {type: box, center: [-3, 0, 0], size: [1, 1, 0.5], "
                                     "yaw_deg: 45}\n"));
  EXPECT_NEAR(terrain.heightAt(2.0, 1.0), 0.2, 1e-9);
  EXPECT_NEAR(terrain.heightAt(2.15, 1.25), 0.2, 1e-9);
  EXPECT_NEAR(terrain.heightAt(2.25, 1.0), 0.0, 1e-9);  // just beyond the box
  EXPECT_NEAR(terrain.heightAt(0.0, 0.0), 0.0, 1e-9);
  // Yawed box: a corner of the unrotated footprint is outside, a point on its diagonal inside.
  EXPECT_NEAR(terrain.heightAt(-3.0 + 0.45, 0.45), 0.0, 1e-9);
  EXPECT_NEAR(terrain.heightAt(-3.0 + 0.65, 0.0), 0.25, 1e-9);
}

TEST(Terrain, PitchedBoxTopFollowsItsSlope) {
  World world;
  // A 2 m long slab pitched by -10 deg (nose up): its top rises along +x.
  Terrain terrain(world, inlineTrack("  - {type: box, center: [0, 0, 0.5], size: [2, 1, 0.1], "
                                     "pitch_deg: -10}\n"));
  const double a = 10 * kDeg;
  const double top_centre = 0.5 + 0.05 / std::cos(a);
  EXPECT_NEAR(terrain.heightAt(0.0, 0.0), top_centre, 1e-9);
  EXPECT_NEAR(terrain.heightAt(0.5, 0.0), top_centre + 0.5 * std::tan(a), 1e-9);
}

TEST(Terrain, RampHeightIsTanAngleTimesDistance) {
  World world;
  Terrain terrain(world,
                  inlineTrack("  - {type: ramp, start: [1, 2], yaw_deg: 30, angle_deg: 15, "
                              "length: 2.0, width: 1.2, plateau: 0.8, descent_angle_deg: 25}\n"));
  const double t = std::tan(15 * kDeg);
  for (double d : {0.1, 0.5, 1.0, 1.5, 1.9}) {
    const auto p = at(1, 2, 30, d, 0.3);
    EXPECT_NEAR(terrain.heightAt(p.x(), p.y()), t * d, 1e-9) << "d = " << d;
  }
  const double top = 2.0 * t;
  const auto plateau = at(1, 2, 30, 2.4, -0.4);
  EXPECT_NEAR(terrain.heightAt(plateau.x(), plateau.y()), top, 1e-9);
  const double td = std::tan(25 * kDeg);
  for (double d : {0.1, 0.5, 0.9}) {  // the descent is top / td = 1.15 m long
    const auto p = at(1, 2, 30, 2.8 + d, 0.0);
    EXPECT_NEAR(terrain.heightAt(p.x(), p.y()), top - td * d, 1e-9) << "descent d = " << d;
  }
  const auto before = at(1, 2, 30, -0.05, 0.0);
  EXPECT_NEAR(terrain.heightAt(before.x(), before.y()), 0.0, 1e-9);
  const auto beside = at(1, 2, 30, 1.0, 0.65);
  EXPECT_NEAR(terrain.heightAt(beside.x(), beside.y()), 0.0, 1e-9);
  const auto after = at(1, 2, 30, 2.8 + top / td + 0.1, 0.0);
  EXPECT_NEAR(terrain.heightAt(after.x(), after.y()), 0.0, 1e-9);
}

TEST(Terrain, StepHeight) {
  World world;
  Terrain terrain(world, inlineTrack("  - {type: step, start: [3, 0], yaw_deg: 90, height: 0.1, "
                                     "length: 1.0, width: 1.4}\n"));
  EXPECT_NEAR(terrain.heightAt(3.0, -0.05), 0.0, 1e-9);
  EXPECT_NEAR(terrain.heightAt(3.0, 0.05), 0.1, 1e-9);
  EXPECT_NEAR(terrain.heightAt(3.6, 0.95), 0.1, 1e-9);
  EXPECT_NEAR(terrain.heightAt(3.0, 1.05), 0.0, 1e-9);
  EXPECT_NEAR(terrain.heightAt(3.75, 0.5), 0.0, 1e-9);
}

TEST(Terrain, StairHeights) {
  World world;
  Terrain terrain(world, inlineTrack("  - {type: stairs, start: [0, 0], count: 3, rise: 0.1, "
                                     "run: 0.3, width: 1.0, top: 0.5, descend: true}\n"));
  EXPECT_NEAR(terrain.heightAt(-0.1, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(terrain.heightAt(0.15, 0.0), 0.1, 1e-9);
  EXPECT_NEAR(terrain.heightAt(0.45, 0.2), 0.2, 1e-9);
  EXPECT_NEAR(terrain.heightAt(0.75, -0.2), 0.3, 1e-9);
  EXPECT_NEAR(terrain.heightAt(1.3, 0.0), 0.3, 1e-9);   // top plateau (0.6 .. 1.4)
  EXPECT_NEAR(terrain.heightAt(1.55, 0.0), 0.2, 1e-9);  // down flight
  EXPECT_NEAR(terrain.heightAt(1.85, 0.0), 0.1, 1e-9);
  EXPECT_NEAR(terrain.heightAt(2.05, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(terrain.heightAt(0.45, 0.55), 0.0, 1e-9);
}

TEST(Terrain, RailsAcrossAndAlong) {
  World world;
  Terrain terrain(world, inlineTrack("  - {type: rails, start: [1, 0], length: 2, count: 2, "
                                     "spacing: 1.0, rail_width: 0.1, height: 0.06}\n"
                                     "  - {type: rails, start: [5, 0], length: 2, count: 2, "
                                     "spacing: 0.8, rail_width: 0.1, height: 0.04, "
                                     "orientation: along}\n"));
  EXPECT_NEAR(terrain.heightAt(1.05, 0.9), 0.06, 1e-9);
  EXPECT_NEAR(terrain.heightAt(2.05, -0.5), 0.06, 1e-9);
  EXPECT_NEAR(terrain.heightAt(1.5, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(terrain.heightAt(1.05, 1.1), 0.0, 1e-9);
  EXPECT_NEAR(terrain.heightAt(6.0, 0.4), 0.04, 1e-9);
  EXPECT_NEAR(terrain.heightAt(6.0, -0.4), 0.04, 1e-9);
  EXPECT_NEAR(terrain.heightAt(6.0, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(terrain.heightAt(7.1, 0.4), 0.0, 1e-9);
}

TEST(Terrain, SteppingFieldCellsHaveTheirHeights) {
  const TrackSpec t = inlineTrack(
      "  - {type: stepping_field, center: [2, -1], yaw_deg: 90, "
      "cells: [3, 4], cell_size: 0.3, gap: 0.02, "
      "heights: [0.02, 0.1], seed: 42}\n");
  const auto& f = std::get<SteppingFieldElement>(t.elements[0].shape);
  const auto h = f.cellHeights();
  World world;
  Terrain terrain(world, t);
  EXPECT_EQ(terrain.geomCount(), 1u + 12u);
  const double p = 0.32, len = 3 * p - 0.02, wid = 4 * p - 0.02;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double u = -0.5 * len + 0.15 + i * p, v = -0.5 * wid + 0.15 + j * p;
      const auto c = at(2, -1, 90, u, v);
      const double hij = h[static_cast<size_t>(i) * 4 + j];
      EXPECT_GE(hij, 0.02);
      EXPECT_LE(hij, 0.1);
      EXPECT_NEAR(terrain.heightAt(c.x(), c.y()), hij, 1e-9) << i << "," << j;
    }
  }
  // In a gap between two cells the ground shows.
  const auto g = at(2, -1, 90, -0.5 * len + 0.31, -0.5 * wid + 0.15);
  EXPECT_NEAR(terrain.heightAt(g.x(), g.y()), 0.0, 1e-9);
}

TEST(Terrain, InclinedBrickTopLiesOnTheTiltedPlane) {
  const TrackSpec t = inlineTrack(
      "  - {type: stepping_field, center: [0, 0], cells: [2, 1], "
      "cell_size: 0.39, height: 0.1, incline_deg: 15}\n");
  World world;
  Terrain terrain(world, t);
  const double a = 15 * kDeg, c = 0.39, h = 0.1;
  const double ur = -0.5 * 2 * c * std::cos(a);  // rear edge of the horizontally centred field
  for (int i = 0; i < 2; ++i) {
    const double s = (i + 0.5) * c;  // along the incline, to the brick's centre
    // The top face centre: the bottom face centre moved by h along the tilted normal.
    const double u = ur + s * std::cos(a) - h * std::sin(a);
    const double z = s * std::sin(a) + h * std::cos(a);
    EXPECT_NEAR(terrain.heightAt(u, 0.1), z, 1e-9) << "brick " << i;
    // Along the top face the height rises with the incline.
    EXPECT_NEAR(terrain.heightAt(u + 0.1, 0.1), z + 0.1 * std::tan(a), 1e-9);
  }
  // Sub-bricks supports stay below the tops; bricks are solid from the ground (no overhang
  // under the rear brick's front).
  EXPECT_GT(terrain.heightAt(ur + 0.01, 0.0), 0.09);
}

namespace {

// Writes an asymmetric 4 x 3 grid (so that any flip of rows, columns or axes shows) and a track
// using it with the given yaw; returns the track.
TrackSpec gridTrack(const std::filesystem::path& dir, double yaw_deg) {
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "grid.csv");
    csv << "# 4 columns along x, 3 rows along y\n0.0, 0.1, 0.2, 0.3\n0.05, 0.15, 0.25, 0.35\n"
           "0.3, 0.2, 0.1, 0.4\n";
  }
  {
    std::ofstream yaml(dir / "track.yaml");
    yaml << "name: hf\nstart: {x: 0, y: 0}\nbounds: {x: [-5, 5], y: [-5, 5]}\n"
            "path: [[0, 0], [1, 0]]\nelements:\n"
            "  - {type: heightfield, center: [1, 2], yaw_deg: "
         << yaw_deg << ", size: [1.5, 1.0], kind: file, file: grid.csv}\n";
  }
  return loadTrack((dir / "track.yaml").string());
}

// Bilinear interpolation of the element's grid at (u, v) in its frame.
double bilinear(const HeightfieldElement& hf, double u, double v) {
  const double fx = (u + 0.5 * hf.size.x()) / hf.dx(), fy = (v + 0.5 * hf.size.y()) / hf.dy();
  const int i = std::min(static_cast<int>(fx), hf.nx - 2),
            j = std::min(static_cast<int>(fy), hf.ny - 2);
  const double tx = fx - i, ty = fy - j;
  const double a = hf.height(i, j) * (1 - tx) + hf.height(i + 1, j) * tx;
  const double b = hf.height(i, j + 1) * (1 - tx) + hf.height(i + 1, j + 1) * tx;
  return a * (1 - ty) + b * ty;
}

}  // namespace

TEST(Terrain, HeightfieldFromFileMatchesItsSamples) {
  const auto dir = std::filesystem::temp_directory_path() / "ebba_test_terrain_hf0";
  const TrackSpec t = gridTrack(dir, 0.0);
  const auto& hf = std::get<HeightfieldElement>(t.elements[0].shape);
  ASSERT_EQ(hf.nx, 4);
  ASSERT_EQ(hf.ny, 3);
  EXPECT_DOUBLE_EQ(hf.height(3, 0), 0.3);  // first row is the -y edge
  EXPECT_DOUBLE_EQ(hf.height(3, 2), 0.4);
  World world;
  Terrain terrain(world, t);
  for (int iy = 0; iy < 3; ++iy) {
    for (int ix = 0; ix < 4; ++ix) {
      // Sample points, nudged inwards so that the ray is inside the field.
      const double x = 1.0 + std::clamp(-0.75 + ix * 0.5, -0.745, 0.745);
      const double y = 2.0 + std::clamp(-0.5 + iy * 0.5, -0.495, 0.495);
      EXPECT_NEAR(terrain.heightAt(x, y), hf.height(ix, iy), 0.005) << ix << "," << iy;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(Terrain, YawedHeightfieldMatchesItsGridEverywhere) {
  // Yawed heightfields are resampled onto an axis-aligned grid (ODE's bounding box of a yawed
  // heightfield is too small): heights inside the rectangle, up to its corners, are kept.
  const auto dir = std::filesystem::temp_directory_path() / "ebba_test_terrain_hf30";
  const TrackSpec t = gridTrack(dir, 30.0);
  const auto& hf = std::get<HeightfieldElement>(t.elements[0].shape);
  World world;
  Terrain terrain(world, t);
  for (double u = -0.7; u <= 0.701; u += 0.1) {
    for (double v = -0.45; v <= 0.451; v += 0.15) {
      const auto p = at(1, 2, 30, u, v);
      EXPECT_NEAR(terrain.heightAt(p.x(), p.y()), bilinear(hf, u, v), 0.005) << u << "," << v;
    }
  }
  // Inside the bounding box but outside the rectangle: ground.
  const auto out = at(1, 2, 30, 0.8, 0.55);
  EXPECT_NEAR(terrain.heightAt(out.x(), out.y()), 0.0, 1e-9);
  std::filesystem::remove_all(dir);
}

TEST(Terrain, HillHeightfieldPeakAndEdge) {
  const TrackSpec t = inlineTrack(
      "  - {type: heightfield, center: [5, 0], size: [4, 4], "
      "resolution: 0.05, kind: hill, amplitude: 0.5, sigma: 1.0}\n");
  const auto& hf = std::get<HeightfieldElement>(t.elements[0].shape);
  World world;
  Terrain terrain(world, t);
  EXPECT_NEAR(terrain.heightAt(5.0, 0.0), 0.5, 1e-6);
  EXPECT_NEAR(terrain.heightAt(4.0, 0.0), hf.height(20, 40), 1e-6);
  EXPECT_GT(terrain.heightAt(4.0, 0.0), 0.2);
  EXPECT_NEAR(terrain.heightAt(5.0, 1.99), 0.0, 3e-3);  // faded to zero at the border
  EXPECT_NEAR(terrain.heightAt(6.5, 1.5), 0.0, 1e-9);   // outside the inscribed circle
  EXPECT_NEAR(terrain.heightAt(7.5, 0.0), 0.0, 1e-9);
}

TEST(Terrain, ProceduralHeightfieldsAreDeterministicPerSeed) {
  auto grid = [](int seed, const char* kind) {
    return std::get<HeightfieldElement>(
               inlineTrack(std::string("  - {type: heightfield, center: [0, 0], size: [1, 1], "
                                       "kind: ") +
                           kind + ", amplitude: 0.05, seed: " + std::to_string(seed) + "}\n")
                   .elements[0]
                   .shape)
        .heights;
  };
  for (const char* kind : {"noise", "gravel"}) {
    const auto a = grid(3, kind), b = grid(3, kind), c = grid(4, kind);
    EXPECT_EQ(a, b) << kind;
    EXPECT_NE(a, c) << kind;
    EXPECT_LE(*std::max_element(a.begin(), a.end()), 0.05 + 1e-12) << kind;
    EXPECT_GT(*std::max_element(a.begin(), a.end()), 0.02) << kind;
    EXPECT_GE(*std::min_element(a.begin(), a.end()), 0.0) << kind;
  }
}

TEST(Terrain, ElevationGridInARotatedFrame) {
  World world;
  // A step whose edge runs along y at x = 1: in a frame yawed by 90 deg (forward = +y) the step
  // is on the grid's right side (negative local y means world +x).
  Terrain terrain(world, inlineTrack("  - {type: step, start: [1, 0], height: 0.1, length: 2, "
                                     "width: 4}\n"));
  const ElevationGrid g = terrain.sample({1.0, 0.0}, M_PI / 2, 0.8, 0.48);
  ASSERT_EQ(g.rows, 10);
  ASSERT_EQ(g.cols, 6);
  ASSERT_EQ(g.heights.size(), 60u);
  EXPECT_DOUBLE_EQ(g.patch, 0.08);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const Eigen::Vector2d w = g.worldCentre(r, c);
      EXPECT_NEAR(g.at(r, c), w.x() > 1.0 ? 0.1 : 0.0, 1e-9) << r << "," << c;
      EXPECT_NEAR(g.at(r, c), c < 3 ? 0.1 : 0.0, 1e-9) << r << "," << c;
    }
  }
  // Patch centres: row 0 is the rear edge (world -y here), column 0 the right edge (world +x).
  EXPECT_NEAR(g.worldCentre(0, 0).x(), 1.0 + 0.2, 1e-12);
  EXPECT_NEAR(g.worldCentre(0, 0).y(), -0.36, 1e-12);
  // Sub-sampling takes the maximum: a patch straddling the edge sees the step.
  const ElevationGrid s = terrain.sample({0.98, 0.0}, 0.0, 0.08, 0.08, 0.08, 3);
  ASSERT_EQ(s.rows, 1);
  EXPECT_NEAR(s.at(0, 0), 0.1, 1e-9);
  const ElevationGrid centre = terrain.sample({0.98, 0.0}, 0.0, 0.08, 0.08);
  EXPECT_NEAR(centre.at(0, 0), 0.0, 1e-9);
}

TEST(Terrain, BoxDroppedOnAStepRestsOnIt) {
  World world;
  Terrain terrain(world, inlineTrack("  - {type: step, start: [-0.5, 0], height: 0.1, "
                                     "length: 1.0, width: 1.0}\n"));
  dBodyID body = dBodyCreate(world.id());
  dMass m;
  dMassSetBoxTotal(&m, 2.0, 0.2, 0.2, 0.1);
  dBodySetMass(body, &m);
  dBodySetPosition(body, 0.0, 0.0, 0.4);
  dGeomID box = dCreateBox(world.robotSpace(), 0.2, 0.2, 0.1);
  dGeomSetBody(box, body);
  GeomInfo info;
  info.owner = GeomOwner::Robot;
  info.robot = 0;
  info.body = 0;
  world.registerGeom(box, info);
  world.registerBody(body);
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(world.step());
  EXPECT_NEAR(dBodyGetPosition(body)[2], 0.1 + 0.05, 2e-3);
  EXPECT_NEAR(dBodyGetLinearVel(body)[2], 0.0, 1e-3);
}

TEST(Terrain, SphereRestsOnHeightfieldHill) {
  World world;
  Terrain terrain(world, inlineTrack("  - {type: heightfield, center: [0, 0], size: [4, 4], "
                                     "kind: hill, amplitude: 0.4, sigma: 1.0}\n"));
  dBodyID body = dBodyCreate(world.id());
  dMass m;
  dMassSetSphereTotal(&m, 1.0, 0.05);
  dBodySetMass(body, &m);
  dBodySetPosition(body, 0.0, 0.0, 0.8);
  dGeomID sphere = dCreateSphere(world.robotSpace(), 0.05);
  dGeomSetBody(sphere, body);
  GeomInfo info;
  info.owner = GeomOwner::Robot;
  world.registerGeom(sphere, info);
  world.registerBody(body);
  for (int i = 0; i < 1000; ++i) ASSERT_TRUE(world.step());
  // On the peak (unstable, but symmetric): it sits on the hill, not on the ground plane.
  EXPECT_NEAR(dBodyGetPosition(body)[2], 0.4 + 0.05, 0.01);
}

TEST(Terrain, StaticShapesDescribeTheGeometry) {
  World world;
  Terrain terrain(world, inlineTrack("  - {type: box, center: [1, 0, 0.1], size: [0.2, 0.2, 0.2], "
                                     "color: [1, 0, 0]}\n"
                                     "  - {type: heightfield, center: [-2, 0], size: [1, 1], "
                                     "resolution: 0.1, kind: hill, amplitude: 0.2}\n"));
  const auto shapes = terrain.staticShapes();
  ASSERT_EQ(shapes->size(), 3u);
  const Shape& plane = (*shapes)[0];
  EXPECT_EQ(plane.kind, ShapeKind::Plane);
  EXPECT_NEAR(plane.size.x(), 44.0, 1e-12);  // bounds 40 m plus 2 m margin each side
  const Shape& box = (*shapes)[1];
  EXPECT_EQ(box.kind, ShapeKind::Box);
  EXPECT_NEAR(box.position.x(), 1.0, 1e-12);
  EXPECT_FLOAT_EQ(box.color.r, 1.0f);
  EXPECT_FLOAT_EQ(box.color.g, 0.0f);
  const Shape& hf = (*shapes)[2];
  ASSERT_EQ(hf.kind, ShapeKind::HeightField);
  ASSERT_TRUE(hf.heightfield);
  EXPECT_EQ(hf.heightfield->nx, 11);
  EXPECT_NEAR(hf.heightfield->height(5, 5), 0.2, 1e-6);
  EXPECT_EQ(hf.body, -1);
}

TEST(Terrain, PathIsDrapedOverTheTerrain) {
  World world;
  Terrain terrain(world, inlineTrack("  - {type: step, start: [0.5, 0], height: 0.1, length: 0.2, "
                                     "width: 1}\n"));
  const auto path = terrain.pathOnTerrain(0.1, 0.01);
  ASSERT_EQ(path->size(), 11u);  // 0, 0.1, ... 1.0
  EXPECT_NEAR(path->front().z(), 0.01, 1e-9);
  EXPECT_NEAR((*path)[6].x(), 0.6, 1e-12);
  EXPECT_NEAR((*path)[6].z(), 0.11, 1e-9);
  EXPECT_NEAR(path->back().x(), 1.0, 1e-12);
}

TEST(Terrain, ShippedTracksBuildAndMatchTheirLayout) {
  for (const std::string name : {"flat", "drc", "indoor", "outdoor"}) {
    const TrackSpec t = loadTrack(resolveTrackFile(name));
    World world;
    Terrain terrain(world, t);
    EXPECT_NEAR(terrain.heightAt(t.start.x, t.start.y), 0.0, 1e-9) << name << ": start on ground";
    EXPECT_LT(terrain.topZ(), 1.0) << name;
    // The path stays on terrain a legged robot can climb: no jump above 0.16 m between points
    // 5 cm apart along it (steps are <= 0.12 m; pallets 0.144 m are reached by ramps).
    double prev = terrain.heightAt(t.path[0].x(), t.path[0].y());
    for (size_t i = 1; i < t.path.size(); ++i) {
      const Eigen::Vector2d a = t.path[i - 1], b = t.path[i];
      const int n = static_cast<int>((b - a).norm() / 0.05);
      for (int k = 1; k <= n; ++k) {
        const Eigen::Vector2d p = a + (b - a) * (double(k) / n);
        const double h = terrain.heightAt(p.x(), p.y());
        EXPECT_LT(std::fabs(h - prev), 0.13) << name << " at " << p.transpose();
        prev = h;
      }
    }
  }
  // DRC: the 0.1 m step and the 15 deg ramp where the track file puts them.
  const TrackSpec drc = loadTrack(resolveTrackFile("drc"));
  World world;
  Terrain terrain(world, drc);
  const auto& ramp = std::get<RampElement>(drc.elements[0].shape);
  EXPECT_NEAR(ramp.angle_deg, 15.0, 1e-12);
  EXPECT_NEAR(terrain.heightAt(ramp.start.x() + 0.5, 0.0), 0.5 * std::tan(15 * kDeg), 1e-9);
  const auto& step = std::get<StepElement>(drc.elements[1].shape);
  EXPECT_NEAR(terrain.heightAt(step.start.x() + 0.5 * step.length, 0.0), 0.1, 1e-9);
}
