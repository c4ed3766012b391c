// Mesh collisions: the mesh readers (STL, OBJ, PLY, COLLADA) and their bad input, convex hulls, and
// a robot whose feet are meshes standing as its sphere feet do, as ODE trimeshes, convex hulls and
// fitted boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>

#include "core/input_error.h"
#include "core/mesh_file.h"
#include "core/resources.h"
#include "core/robot_description.h"
#include "sim/simulation.h"
#include "sim/track.h"

#include "robot_copy_fixture.h"

using namespace ebba;
using namespace ebba::sim;
namespace fs = std::filesystem;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ebba_mesh_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The unit cube centred at the origin: 8 vertices, 6 quads.
const char* kCubeObj =
    "# a cube\n"
    "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
    "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

TriangleMesh cube() {
  const fs::path d = tempDir("cube");
  std::ofstream(d / "cube.obj") << kCubeObj;
  return readMeshFile((d / "cube.obj").string());
}

std::string errorOf(const fs::path& file, const std::string& content) {
  std::ofstream(file, std::ios::binary) << content;
  try {
    readMeshFile(file.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MeshFile, ObjQuadsBecomeTriangles) {
  const TriangleMesh m = cube();
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(m.boundsMin().isApprox(Eigen::Vector3d::Constant(-0.5)));
  EXPECT_TRUE(m.boundsMax().isApprox(Eigen::Vector3d::Constant(0.5)));
}

TEST(MeshFile, BallMeshRoundTripsThroughObj) {
  const TriangleMesh ball = ballMesh(0.1, 3);
  EXPECT_EQ(ball.triangles.size(), 8u * 64u);
  for (const auto& v : ball.vertices) EXPECT_NEAR(v.norm(), 0.1, 1e-12);
  const fs::path d = tempDir("ball");
  writeObj(ball, (d / "ball.obj").string());
  const TriangleMesh back = readMeshFile((d / "ball.obj").string());
  ASSERT_EQ(back.vertices.size(), ball.vertices.size());
  ASSERT_EQ(back.triangles, ball.triangles);
  for (size_t i = 0; i < ball.vertices.size(); ++i) {
    EXPECT_TRUE(back.vertices[i].isApprox(ball.vertices[i], 1e-15));
  }
}

TEST(MeshFile, StlAndPlyInBothEncodingsReadTheSameCube) {
  const TriangleMesh c = cube();
  const fs::path d = tempDir("formats");
  // ASCII and binary STL of the cube's triangles.
  std::ostringstream ascii;
  ascii << "solid cube\n";
  std::string binary(80, ' ');
  const uint32_t n = static_cast<uint32_t>(c.triangles.size());
  binary.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : c.triangles) {
    ascii << " facet normal 0 0 0\n  outer loop\n";
    const float normal[3] = {0, 0, 0};
    binary.append(reinterpret_cast<const char*>(normal), 12);
    for (int i : t) {
      const Eigen::Vector3d& p = c.vertices[i];
      ascii << "   vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
      const float xyz[3] = {float(p.x()), float(p.y()), float(p.z())};
      binary.append(reinterpret_cast<const char*>(xyz), 12);
    }
    ascii << "  endloop\n endfacet\n";
    binary.append(2, '\0');
  }
  ascii << "endsolid cube\n";
  std::ofstream(d / "a.stl") << ascii.str();
  std::ofstream(d / "b.STL", std::ios::binary) << binary;
  // ASCII and binary little-endian PLY with indexed vertices.
  std::ostringstream header;
  header << "ply\nformat %s 1.0\ncomment a cube\nelement vertex 8\nproperty float x\n"
         << "property float y\nproperty float z\nelement face 12\n"
         << "property list uchar int vertex_indices\nend_header\n";
  std::string h = header.str();
  const std::string plyAscii = std::regex_replace(h, std::regex("%s"), "ascii");
  std::string plyBinary = std::regex_replace(h, std::regex("%s"), "binary_little_endian");
  std::ostringstream body;
  for (const auto& p : c.vertices) {
    body << p.x() << " " << p.y() << " " << p.z() << "\n";
    const float xyz[3] = {float(p.x()), float(p.y()), float(p.z())};
    plyBinary.append(reinterpret_cast<const char*>(xyz), 12);
  }
  for (const auto& t : c.triangles) {
    body << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    plyBinary.push_back(3);
    const int32_t idx[3] = {t[0], t[1], t[2]};
    plyBinary.append(reinterpret_cast<const char*>(idx), 12);
  }
  std::ofstream(d / "c.ply") << plyAscii << body.str();
  std::ofstream(d / "d.ply", std::ios::binary) << plyBinary;
  for (const char* f : {"a.stl", "b.STL", "c.ply", "d.ply"}) {
    const TriangleMesh m = readMeshFile((d / f).string());
    EXPECT_EQ(m.triangles.size(), 12u) << f;
    EXPECT_TRUE(m.boundsMin().isApprox(c.boundsMin())) << f;
    EXPECT_TRUE(m.boundsMax().isApprox(c.boundsMax())) << f;
    // The same triangles, vertex for vertex.
    for (size_t t = 0; t < m.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(m.vertices[m.triangles[t][k]].isApprox(c.vertices[c.triangles[t][k]]))
            << f << " triangle " << t;
      }
    }
  }
}

// COLLADA as ROS description packages ship it: the ANYmal B's shank (Blender export, three
// <triangles> primitives, a node matrix, metres), and a scene node's transform and unit applied.
TEST(MeshFile, ColladaReadsTheSceneGeometriesInTheAssetUnit) {
  const TriangleMesh foot =
      readMeshFile(std::string(EBBA_TEST_DATA_DIR) +
                   "/robots/public/anymal_b_simple_description/meshes/anymal_foot.dae");
  EXPECT_EQ(foot.triangles.size(), 81u + 4484u + 39u);
  const Eigen::Vector3d size = foot.boundsMax() - foot.boundsMin();
  // In the file's units (the URDF scales it by 0.001): a shank a few hundred mm long.
  EXPECT_GT(size.maxCoeff(), 100.0);
  EXPECT_LT(size.maxCoeff(), 1000.0);
  const fs::path d = tempDir("dae");
  std::ofstream(d / "tri.dae")
      << "<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\">\n"
         "<asset><unit meter=\"0.01\"/><up_axis>Z_UP</up_axis></asset>\n"
         "<library_geometries><geometry id=\"g\"><mesh>\n"
         "<source id=\"p\"><float_array count=\"12\">0 0 0 1 0 0 0 1 0 1 1 0</float_array>\n"
         "<technique_common><accessor source=\"#a\" count=\"4\" stride=\"3\"/>"
         "</technique_common></source>\n"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
         "<polylist count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
         "<input semantic=\"NORMAL\" source=\"#n\" offset=\"1\"/>\n"
         "<vcount>4</vcount><p>0 0 1 0 3 0 2 0</p></polylist>\n"
         "</mesh></geometry></library_geometries>\n"
         "<library_visual_scenes><visual_scene id=\"s\"><node>"
         "<translate>0 0 5</translate><scale>2 2 2</scale>"
         "<instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>\n"
         "<scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
  const TriangleMesh quad = readMeshFile((d / "tri.dae").string());
  ASSERT_EQ(quad.triangles.size(), 2u);  // the quad as a fan
  // 0.01 m per unit, then translate 5 and scale 2: x, y in [0, 0.02] m, z = 0.05 m.
  EXPECT_TRUE(quad.boundsMin().isApprox(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_TRUE(quad.boundsMax().isApprox(Eigen::Vector3d(0.02, 0.02, 0.05)));
}

TEST(MeshFile, BadFilesNameTheFileAndTheLine) {
  const fs::path d = tempDir("bad");
  struct Case {
    const char* file;
    std::string content, expect;
  };
  const std::vector<Case> cases = {
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "index.obj:4: vertex index 3"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\n", "nan.obj:2: 'nan' is not a finite number"},
      {"word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "word.obj:4: 'x' is not a vertex"},
      {"empty.obj", "# nothing\nv 0 0 0\n", "no triangles"},
      {"facet.stl",
       "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
       "facet.stl:6: a facet needs 3 vertices"},
      {"junk.stl", std::string(100, 'x'), "not an STL file"},
      {"fmt.ply", "ply\nformat binary_big_endian 1.0\nend_header\n", "fmt.ply:2: PLY format"},
      {"noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", "no end_header"},
      {"short.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n0 0 0\n1 0 0\n",
       "ends before its elements"},
      {"range.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
       "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
       "vertex index 7 out of range"},
      {"model.3ds", "3DS", "not '.3ds'"},
      {"root.dae", "<robot/>", "root.dae:1: not a COLLADA file"},
      {"broken.dae", "<COLLADA><asset>\n</COLLADA>", "broken.dae:2: invalid COLLADA"},
      {"index.dae",
       "<COLLADA>\n<library_geometries><geometry id=\"g\"><mesh>\n"
       "<source id=\"p\"><float_array>0 0 0 1 0 0 0 1 0</float_array></source>\n"
       "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
       "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>\n"
       "<p>0 1 5</p></triangles>\n</mesh></geometry></library_geometries></COLLADA>\n",
       "index.dae:6: vertex index 5 out of range (3 positions)"},
      {"url.dae",
       "<COLLADA>\n<library_visual_scenes><visual_scene id=\"s\"><node>\n"
       "<instance_geometry url=\"#nothing\"/></node></visual_scene></library_visual_scenes>\n"
       "</COLLADA>\n",
       "url.dae:3: instance_geometry names '#nothing'"},
  };
  for (const Case& c : cases) {
    const std::string e = errorOf(d / c.file, c.content);
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.file << ": " << e;
    EXPECT_NE(e.find(c.file), std::string::npos) << e;
  }
  try {
    readMeshFile((d / "missing.stl").string());
    ADD_FAILURE() << "a missing file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.stl"), std::string::npos);
  }
}

namespace {

// Closed and convex: every directed edge's reverse is on another face, and every point of
// `cloud` is inside or on every face's plane.
void expectClosedConvexHullOf(const TriangleMesh& hull, const std::vector<Eigen::Vector3d>& cloud) {
  std::multiset<std::pair<int, int>> edges;
  for (const auto& t : hull.triangles) {
    for (int k = 0; k < 3; ++k) edges.insert({t[k], t[(k + 1) % 3]});
  }
  for (const auto& [u, v] : edges) {
    EXPECT_EQ(edges.count({v, u}), 1u) << "edge " << u << "-" << v;
  }
  EXPECT_EQ(static_cast<long>(hull.vertices.size()) - static_cast<long>(edges.size() / 2) +
                static_cast<long>(hull.triangles.size()),
            2);  // Euler: a closed surface of genus 0
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& p0 = hull.vertices[t[0]];
    const Eigen::Vector3d n =
        (hull.vertices[t[1]] - p0).cross(hull.vertices[t[2]] - p0).normalized();
    for (const auto& p : cloud) EXPECT_LE(n.dot(p - p0), 1e-9);
  }
}

}  // namespace

TEST(MeshFile, ConvexHullOfACubeWithADentAndAnInnerPoint) {
  TriangleMesh m = cube();
  // A dent: the top face's centre pushed down, and a point inside.
  m.vertices.emplace_back(0.0, 0.0, 0.2);
  m.vertices.emplace_back(0.1, -0.1, 0.0);
  m.triangles.push_back({6, 7, 8});
  const TriangleMesh hull = convexHull(m, "cube");
  EXPECT_EQ(hull.vertices.size(), 8u);  // the corners only
  EXPECT_EQ(hull.triangles.size(), 12u);
  expectClosedConvexHullOf(hull, m.vertices);
  // A flat mesh has no hull with volume: an error naming it.
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  flat.triangles = {{0, 1, 2}, {1, 3, 2}};
  try {
    convexHull(flat, "link 'plate'");
    ADD_FAILURE() << "a flat mesh got a hull";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("link 'plate'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("flat"), std::string::npos) << e.what();
  }
}

namespace {

// A copy of the shipped quadruped whose four sphere feet (radius 0.025 m) are collision meshes
// of a ball of the same radius, `extra` appended to its robot.yaml.
std::string meshFootQuadruped(const std::string& name, const std::string& extra) {
  const fs::path d = tempDir(name);
  const fs::path src = fs::path(resourceRoot()) / "robots" / "quadruped";
  std::string urdf = slurp((src / "robot.urdf").string());
  const std::regex foot(R"((<collision>\s*<origin[^>]*>\s*<geometry>\s*)<sphere radius="0.025"/>)");
  const std::string replaced =
      std::regex_replace(urdf, foot, "$1<mesh filename=\"meshes/ball.obj\"/>");
  size_t feet = 0;
  for (size_t at = replaced.find("meshes/ball.obj"); at != std::string::npos;
       at = replaced.find("meshes/ball.obj", at + 1))
    ++feet;
  EXPECT_EQ(feet, 4u) << "the quadruped's URDF has not four sphere foot collisions any more";
  std::ofstream(d / "robot.urdf") << replaced;
  std::ofstream(d / "robot.yaml") << slurp((src / "robot.yaml").string()) << extra;
  fs::create_directories(d / "meshes");
  writeObj(ballMesh(0.025, 2), (d / "meshes" / "ball.obj").string());
  return d.string();
}

struct Stand {
  double height = 0.0, weight_share = 0.0, penetration = 0.0;
};

Stand standFor(const std::string& dir, double seconds) {
  auto d = std::make_shared<const RobotDescription>(loadRobotDescription(dir));
  auto t = std::make_shared<const TrackSpec>(loadTrack(resolveTrackFile("flat")));
  Simulation s(d, t);
  EXPECT_TRUE(s.run(seconds)) << dir << " diverged";
  Stand r;
  r.height = s.robot().groundTruth().position.z();
  double fz = 0.0;
  for (const auto& f : s.robot().sensors().foot_force) fz += f.z();
  r.weight_share = fz / (d->totalMass() * 9.81);
  r.penetration = s.maxPenetration();
  return r;
}

}  // namespace

TEST(MeshCollision, MeshFeetLoadAsTrimeshesOrFittedBoxes) {
  const RobotDescription tri = loadRobotDescription(meshFootQuadruped("tri", ""));
  const RobotDescription box =
      loadRobotDescription(meshFootQuadruped("box", "collision_meshes: box\n"));
  const RobotDescription hull =
      loadRobotDescription(meshFootQuadruped("hull", "collision_meshes: convex_hull\n"));
  EXPECT_EQ(tri.mesh_collision, MeshCollision::Trimesh);
  for (const LegSpec& leg : tri.legs) {
    const CollisionSpec& c = tri.links[leg.foot_link].collisions.at(0);
    ASSERT_EQ(c.kind, CollisionKind::Mesh);
    ASSERT_TRUE(c.mesh);
    EXPECT_EQ(c.mesh->triangles.size(), 128u);
    EXPECT_NEAR(c.size.z(), 0.05, 1e-9);
    EXPECT_NE(c.mesh_file.find("meshes/ball.obj"), std::string::npos);
    EXPECT_FALSE(c.convex);
    const CollisionSpec& h = hull.links[leg.foot_link].collisions.at(0);
    ASSERT_EQ(h.kind, CollisionKind::Mesh);
    EXPECT_TRUE(h.convex);
    ASSERT_TRUE(h.mesh);
    EXPECT_EQ(h.mesh->triangles.size(), 128u);  // every vertex of the ball is on its hull
    expectClosedConvexHullOf(*h.mesh, c.mesh->vertices);
    const CollisionSpec& b = box.links[leg.foot_link].collisions.at(0);
    ASSERT_EQ(b.kind, CollisionKind::Box);
    EXPECT_FALSE(b.mesh);
    EXPECT_TRUE(b.size.isApprox(Eigen::Vector3d::Constant(0.05), 1e-9));
    EXPECT_TRUE(b.origin.translation().isZero(1e-9));  // the ball's box is centred on it
  }
}

// The ball's lowest point is the sphere's, and the fitted box's bottom too: all three stand
// at the sphere-footed robot's height and carry its weight on the feet.
TEST(MeshCollision, MeshFeetStandAsSphereFeetDo) {
  const Stand sphere = standFor(resolveRobotDir("quadruped"), 3.0);
  const Stand tri = standFor(meshFootQuadruped("standtri", ""), 3.0);
  const Stand box = standFor(meshFootQuadruped("standbox", "collision_meshes: box\n"), 3.0);
  const Stand hull =
      standFor(meshFootQuadruped("standhull", "collision_meshes: convex_hull\n"), 3.0);
  EXPECT_NEAR(hull.height, sphere.height, 0.002);
  EXPECT_NEAR(hull.weight_share, 1.0, 0.05);
  EXPECT_LT(hull.penetration, 0.002);
  EXPECT_NEAR(tri.height, sphere.height, 0.002);
  EXPECT_NEAR(box.height, sphere.height, 0.002);
  EXPECT_NEAR(tri.weight_share, 1.0, 0.05);
  EXPECT_NEAR(box.weight_share, 1.0, 0.05);
  EXPECT_LT(tri.penetration, 0.002);
  EXPECT_LT(box.penetration, 0.002);
}

TEST(MeshCollision, BadMeshCollisionsNameTheUrdfLine) {
  const std::string dir = meshFootQuadruped("badline", "");
  std::ofstream(fs::path(dir) / "meshes" / "ball.obj") << "v 0 0 0\nf 1 2 3\n";
  try {
    loadRobotDescription(dir);
    ADD_FAILURE() << "a broken collision mesh loaded";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("robot.urdf:"), std::string::npos) << m;
    EXPECT_NE(m.find("collision mesh 'meshes/ball.obj'"), std::string::npos) << m;
    EXPECT_NE(m.find("ball.obj:2: vertex index 1 out of range"), std::string::npos) << m;
  }
  const std::string yaml = meshFootQuadruped("badmode", "collision_meshes: hull\n");
  try {
    loadRobotDescription(yaml);
    ADD_FAILURE() << "an unknown collision_meshes loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("collision_meshes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("trimesh, convex_hull, box"), std::string::npos)
        << e.what();
  }
}
