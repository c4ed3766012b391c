// MeshCache: URDF mesh visuals read through osgDB (dae, stl, obj, ply), with the URDF's scale and
// colour; a file that cannot be read is reported, not drawn. Needs no OpenGL context.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <osg/ComputeBoundsVisitor>
#include <osg/Material>

#include "widgets/mesh_cache.h"

namespace fs = std::filesystem;
using namespace ebba;

namespace {

// A tetrahedron spanning (0..1, 0..2, 0..3) in each format.
std::string writeMesh(const std::string& ext) {
  const fs::path p =
      fs::temp_directory_path() / ("ebba_mesh_" + std::to_string(::getpid()) + "." + ext);
  std::ofstream o(p);
  const char* v[4] = {"0 0 0", "1 0 0", "0 2 0", "0 0 3"};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  if (ext == "stl") {
    o << "solid t\n";
    for (const auto& t : f) {
      o << " facet normal 0 0 0\n  outer loop\n";
      for (int k : t) o << "   vertex " << v[k] << "\n";
      o << "  endloop\n endfacet\n";
    }
    o << "endsolid t\n";
  } else if (ext == "obj") {
    for (const char* p3 : v) o << "v " << p3 << "\n";
    for (const auto& t : f) o << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  } else if (ext == "ply") {
    o << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    for (const char* p3 : v) o << p3 << "\n";
    for (const auto& t : f) o << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
  return p.string();
}

sim::Shape meshShape(const std::string& file, const Eigen::Vector3d& scale) {
  sim::Shape s;
  s.kind = sim::ShapeKind::Mesh;
  s.mesh_file = std::make_shared<const std::string>(file);
  s.mesh_scale = scale;
  s.color = {0.9f, 0.1f, 0.1f, 1.0f};
  return s;
}

osg::BoundingBox bounds(osg::Node* n) {
  osg::ComputeBoundsVisitor v;
  n->accept(v);
  return v.getBoundingBox();
}

}  // namespace

class MeshFormats : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshFormats, ReadAndScaledByTheUrdfScale) {
  const std::string file = writeMesh(GetParam());
  widgets::MeshCache cache;
  osg::ref_ptr<osg::Node> n = cache.node(meshShape(file, {0.5, 0.5, 2.0}));
  EXPECT_TRUE(cache.errors().empty()) << file;
  const osg::BoundingBox b = bounds(n);
  ASSERT_TRUE(b.valid()) << file;
  EXPECT_NEAR(b.xMax(), 0.5, 1e-5);
  EXPECT_NEAR(b.yMax(), 1.0, 1e-5);
  EXPECT_NEAR(b.zMax(), 6.0, 1e-5);
  EXPECT_NEAR(b.xMin(), 0.0, 1e-5);
  // The URDF's colour overrides the file's materials.
  const osg::Material* m = dynamic_cast<const osg::Material*>(
      n->getStateSet()->getAttribute(osg::StateAttribute::MATERIAL));
  ASSERT_NE(m, nullptr);
  EXPECT_FLOAT_EQ(m->getDiffuse(osg::Material::FRONT).r(), 0.9f);
  fs::remove(file);
}

INSTANTIATE_TEST_SUITE_P(Osgdb, MeshFormats, ::testing::Values("stl", "obj", "ply"));

// A Collada mesh of a published URDF (ANYmal's shank, in mm with scale 0.001): read once and
// shared by every shape that shows it.
TEST(MeshCache, ColladaFromAPublicUrdfIsReadOnceAndShared) {
  const std::string dae = std::string(EBBA_TEST_DATA_DIR) +
                          "/robots/public/anymal_b_simple_description/meshes/anymal_foot.dae";
  widgets::MeshCache cache;
  sim::Shape s = meshShape(dae, Eigen::Vector3d::Constant(0.001));
  s.mesh_colored = false;  // no URDF colour: the file's own materials
  osg::ref_ptr<osg::Node> a = cache.node(s);
  osg::ref_ptr<osg::Node> b = cache.node(s);
  ASSERT_TRUE(cache.errors().empty());
  auto* ta = a->asGroup();
  auto* tb = b->asGroup();
  ASSERT_EQ(ta->getNumChildren(), 1u);
  EXPECT_EQ(ta->getChild(0), tb->getChild(0));  // one loaded model
  EXPECT_EQ(a->getStateSet()->getAttribute(osg::StateAttribute::MATERIAL), nullptr);
  // The adapter is a 0.32 m long rod: in metres after the scale.
  const osg::BoundingBox bb = bounds(a);
  ASSERT_TRUE(bb.valid());
  const double longest =
      std::max({bb.xMax() - bb.xMin(), bb.yMax() - bb.yMin(), bb.zMax() - bb.zMin()});
  EXPECT_GT(longest, 0.2);
  EXPECT_LT(longest, 0.5);
}

TEST(MeshCache, UnreadableFileIsReportedAndDrawsNothing) {
  const fs::path p = fs::temp_directory_path() / "ebba_mesh_garbage.stl";
  std::ofstream(p) << "this is not a mesh";
  widgets::MeshCache cache;
  osg::ref_ptr<osg::Node> n = cache.node(meshShape(p.string(), Eigen::Vector3d::Ones()));
  ASSERT_EQ(cache.errors().count(p.string()), 1u);
  EXPECT_EQ(n->asGroup()->getNumChildren(), 0u);
  fs::remove(p);
}
