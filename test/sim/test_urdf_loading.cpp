// URDF loading as ROS users know it: massless links on fixed joints (the usual `base` -> `trunk`),
// package:// and file:// mesh URIs, and every input urdfdom mishandles (dropped collisions,
// unexpanded xacro, a document nested 200,000 deep) giving an error with file, line and link.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/input_error.h"
#include "core/resources.h"
#include "core/robot_description.h"
#include "core/urdf_loader.h"
#include "sim/robot.h"
#include "sim/world.h"

using namespace ebba;
namespace fs = std::filesystem;

namespace {

const std::string kData = EBBA_TEST_DATA_DIR;
const std::string kPublic = kData + "/robots/public/";

// A robot folder with the arm test robot's YAML (base link renamed if asked) and a given URDF.
class UrdfCase : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ebba_urdf_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::remove_all(dir_);
    setRobotPackagePath({});
    unsetenv("ROS_PACKAGE_PATH");
  }
  void write(const std::string& urdf, const std::string& base = "body") {
    std::ofstream(dir_ / "robot.urdf") << urdf;
    std::ofstream(dir_ / "robot.yaml")
        << "name: t\nurdf: robot.urdf\nbase_link: " << base
        << "\nlegs:\n  - name: arm\n    joints: [shoulder]\n    foot_link: foot\n"
           "stand_pose: {shoulder: 0.0}\nstand_height: 0.05\n";
  }
  // Loads and returns the error message ("" if it loaded).
  std::string load() {
    try {
      loadRobotDescription(dir_.string());
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string file() const { return (dir_ / "robot.urdf").string(); }
  fs::path dir_;
};

// The arm robot of test/sim/data/robots/arm with `body_extra` inside <link name="body"> and
// `extra` before </robot>; `root` replaces the body link's inertial when given.
std::string arm(const std::string& body_extra = "", const std::string& extra = "",
                const std::string& inertial =
                    "<inertial><origin xyz=\"0 0 0.05\"/><mass "
                    "value=\"20.0\"/><inertia ixx=\"0.4333\" ixy=\"0\" "
                    "ixz=\"0\" iyy=\"0.4333\" iyz=\"0\" "
                    "izz=\"0.8333\"/></inertial>") {
  return "<?xml version=\"1.0\"?>\n"
         "<robot name=\"arm\">\n"
         "  <link name=\"body\">\n"
         "    " +
         inertial +
         "\n"
         "    <collision><origin xyz=\"0 0 0.05\"/><geometry><box size=\"0.5 0.5 "
         "0.1\"/></geometry></collision>\n" +
         body_extra +
         "  </link>\n"
         "  <link name=\"arm\">\n"
         "    <inertial><origin xyz=\"0.15 0 0\"/><mass value=\"0.5\"/><inertia ixx=\"0.0001\" "
         "ixy=\"0\" ixz=\"0\" iyy=\"0.00385\" iyz=\"0\" izz=\"0.00385\"/></inertial>\n"
         "    <collision><origin xyz=\"0.15 0 0\" rpy=\"0 1.5707963 0\"/><geometry><capsule "
         "radius=\"0.01\" length=\"0.28\"/></geometry></collision>\n"
         "  </link>\n"
         "  <link name=\"foot\">\n"
         "    <inertial><mass value=\"0.1\"/><inertia ixx=\"1e-5\" ixy=\"0\" ixz=\"0\" "
         "iyy=\"1e-5\" iyz=\"0\" izz=\"1e-5\"/></inertial>\n"
         "    <collision><geometry><sphere radius=\"0.02\"/></geometry></collision>\n"
         "  </link>\n"
         "  <joint name=\"shoulder\" type=\"revolute\">\n"
         "    <parent link=\"body\"/><child link=\"arm\"/>\n"
         "    <origin xyz=\"0.25 0 0.3\"/><axis xyz=\"0 1 0\"/>\n"
         "    <limit lower=\"-2.0\" upper=\"2.0\" effort=\"30\" velocity=\"3.0\"/>\n"
         "  </joint>\n"
         "  <joint name=\"foot_fixed\" type=\"fixed\">\n"
         "    <parent link=\"arm\"/><child link=\"foot\"/><origin xyz=\"0.3 0 0\"/>\n"
         "  </joint>\n" +
         extra + "</robot>\n";
}

const std::string kMasslessRoot =
    "  <link name=\"base\"/>\n"
    "  <joint name=\"floating_base\" type=\"fixed\">\n"
    "    <parent link=\"base\"/><child link=\"body\"/><origin xyz=\"0 0 0.1\"/>\n"
    "  </joint>\n";

}  // namespace

TEST_F(UrdfCase, TheArmLoads) {
  write(arm());
  EXPECT_EQ(load(), "");
}

// The usual ROS root: a massless `base` fixed to the body that carries the mass. Gazebo and
// PyBullet accept it; so does EBBA, and the simulator merges both into one body.
TEST_F(UrdfCase, MasslessRootOnAFixedJointIsMerged) {
  write(arm("", kMasslessRoot), "base");
  ASSERT_EQ(load(), "");
  const RobotDescription d = loadRobotDescription(dir_.string());
  EXPECT_EQ(d.links[0].name, "base");
  EXPECT_EQ(d.links[0].mass, 0.0);
  sim::World world;
  sim::Robot robot(world, d, 0, 1);
  EXPECT_EQ(robot.bodyCount(), 2);  // base + body, and the arm with its foot
  EXPECT_NEAR(robot.totalMass(), 20.6, 1e-9);
}

TEST_F(UrdfCase, MasslessRootWithoutAnyMassNamesTheRootAndLine) {
  write(arm("", kMasslessRoot, "<!-- no inertial -->"), "base");
  const std::string e = load();
  EXPECT_NE(e.find("robot.urdf:"), std::string::npos) << e;
  EXPECT_NE(e.find("root link 'base' and the links fixed to it have no mass"), std::string::npos)
      << e;
}

// urdfdom drops a <cylinder> without length and a <box> of size -inf silently; the foot then
// has no collision and the error used to blame robot.yaml. Now: the URDF's file, line, link.
TEST_F(UrdfCase, CylinderWithoutLengthNamesUrdfLineAndLink) {
  std::string u = arm();
  const std::string from = "<sphere radius=\"0.02\"/>";
  u.replace(u.find(from), from.size(), "<cylinder radius=\"0.02\"/>");
  write(u);
  const std::string e = load();
  EXPECT_NE(e.find(file() + ":13:"), std::string::npos) << e;
  EXPECT_NE(e.find("link 'foot'"), std::string::npos) << e;
  EXPECT_NE(e.find("<cylinder> needs a length"), std::string::npos) << e;
  EXPECT_EQ(e.find("robot.yaml"), std::string::npos) << e;
}

TEST_F(UrdfCase, BoxOfSizeMinusInfinityNamesUrdfLineAndLink) {
  std::string u = arm();
  const std::string from = "<box size=\"0.5 0.5 0.1\"/>";
  u.replace(u.find(from), from.size(), "<box size=\"0.5 -inf 0.1\"/>");
  write(u);
  const std::string e = load();
  EXPECT_NE(e.find(file() + ":5:"), std::string::npos) << e;
  EXPECT_NE(e.find("link 'body'"), std::string::npos) << e;
  EXPECT_NE(e.find("size must be 3 finite numbers > 0"), std::string::npos) << e;
}

TEST_F(UrdfCase, ErrorsCarryTheLineOfTheLinkOrJoint) {
  std::string u = arm();
  const std::string from = "iyy=\"0.00385\"";
  u.replace(u.find(from), from.size(), "iyy=\"0.5\"");  // violates the triangle inequality
  write(u);
  std::string e = load();
  EXPECT_NE(e.find(file() + ":7:"), std::string::npos) << e;
  EXPECT_NE(e.find("link 'arm': inertia tensor is not physical"), std::string::npos) << e;

  u = arm();
  u.replace(u.find("type=\"revolute\""), 15, "type=\"prismatic\"");
  write(u);
  e = load();
  EXPECT_NE(e.find(file() + ":15:"), std::string::npos) << e;
  EXPECT_NE(e.find("joint 'shoulder': type 'prismatic' is not supported"), std::string::npos) << e;
}

TEST_F(UrdfCase, MalformedXmlNamesTheLine) {
  std::string u = arm();
  u.replace(u.find("</joint>"), 8, "</jiont>");
  write(u);
  const std::string e = load();
  EXPECT_NE(e.find(file() + ":"), std::string::npos) << e;
  EXPECT_NE(e.find("XML error"), std::string::npos) << e;
}

// 200,000 nested elements used to overflow the stack inside the XML parser (SIGSEGV).
TEST_F(UrdfCase, DeeplyNestedXmlIsRejectedWithoutCrashing) {
  std::string u = "<?xml version=\"1.0\"?>\n<robot name=\"deep\">\n";
  for (int i = 0; i < 200000; ++i) u += "<a>";
  for (int i = 0; i < 200000; ++i) u += "</a>";
  u += "\n</robot>\n";
  write(u);
  const std::string e = load();
  EXPECT_NE(e.find(file() + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("nested deeper than 64"), std::string::npos) << e;
}

TEST_F(UrdfCase, DepthScanIgnoresCommentsCdataAndQuotedBrackets) {
  write(arm("    <!-- <a><b><c> -->\n",
            "  <gazebo reference=\"a&lt;b\"><![CDATA[<x><y>]]></gazebo>\n"));
  EXPECT_EQ(load(), "");
}

TEST_F(UrdfCase, XacroInputSaysToRunXacroFirst) {
  write(arm("", "  <xacro:include filename=\"$(find go1_description)/xacro/leg.xacro\"/>\n"));
  std::string e = load();
  EXPECT_NE(e.find(file() + ":"), std::string::npos) << e;
  EXPECT_NE(e.find("run `xacro"), std::string::npos) << e;

  std::string u = arm();
  const std::string box = "<box size=\"0.5 0.5 0.1\"/>";
  u.replace(u.find(box), box.size(), "<box size=\"${body_length} 0.5 0.1\"/>");
  write(u);
  e = load();
  EXPECT_NE(e.find(file() + ":5:"), std::string::npos) << e;
  EXPECT_NE(e.find("xacro expression"), std::string::npos) << e;
}

TEST_F(UrdfCase, AnUnresolvedCollisionMeshNamesLinkFileAndLine) {
  std::string u = arm();
  const std::string sphere = "<sphere radius=\"0.02\"/>";
  u.replace(u.find(sphere), sphere.size(), "<mesh filename=\"package://p/foot.stl\"/>");
  write(u);
  const std::string e = load();
  EXPECT_NE(e.find(file() + ":13:"), std::string::npos) << e;
  EXPECT_NE(e.find("link 'foot': collision mesh"), std::string::npos) << e;
  EXPECT_NE(e.find("package://p/foot.stl"), std::string::npos) << e;
}

// Mesh visuals: package:// through the package path (the CLI's --package-path, then
// $ROS_PACKAGE_PATH), file:// and plain paths relative to the URDF.
TEST_F(UrdfCase, PackageUrisResolveThroughThePackagePath) {
  const fs::path pkg = dir_ / "ws" / "src" / "my_robot_description";
  fs::create_directories(pkg / "meshes");
  std::ofstream(pkg / "package.xml") << "<package><name>my_robot_description</name></package>";
  std::ofstream(pkg / "meshes" / "body.stl") << "solid s\nendsolid s\n";
  const std::string visual =
      "    <visual><geometry><mesh filename=\"package://my_robot_description/meshes/body.stl\" "
      "scale=\"0.001 0.001 0.002\"/></geometry><material name=\"m\"><color rgba=\"1 0 0 "
      "1\"/></material></visual>\n";
  write(arm(visual));

  std::string e = load();
  EXPECT_NE(e.find(file() + ":6:"), std::string::npos) << e;
  EXPECT_NE(e.find("link 'body'"), std::string::npos) << e;
  EXPECT_NE(e.find("no package 'my_robot_description'"), std::string::npos) << e;
  EXPECT_NE(e.find("--package-path"), std::string::npos) << e;

  setRobotPackagePath({(dir_ / "ws").string()});  // a workspace: the package is in src/
  ASSERT_EQ(load(), "");
  const RobotDescription d = loadRobotDescription(dir_.string());
  ASSERT_EQ(d.links[0].visuals.size(), 1u);
  const VisualSpec& v = d.links[0].visuals[0];
  EXPECT_EQ(v.kind, VisualKind::Mesh);
  EXPECT_EQ(fs::path(v.mesh_file), fs::absolute(pkg / "meshes" / "body.stl").lexically_normal());
  EXPECT_EQ(v.mesh_scale, Eigen::Vector3d(0.001, 0.001, 0.002));
  ASSERT_TRUE(v.rgba.has_value());
  EXPECT_EQ(*v.rgba, Eigen::Vector4f(1, 0, 0, 1));

  setRobotPackagePath({});
  setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (dir_ / "ws" / "src").string()).c_str(), 1);
  EXPECT_EQ(load(), "");
}

TEST_F(UrdfCase, FileUrisAndRelativePathsResolveFromTheUrdf) {
  fs::create_directories(dir_ / "meshes");
  std::ofstream(dir_ / "meshes" / "a.obj") << "v 0 0 0\n";
  for (const std::string& uri :
       std::vector<std::string>{"meshes/a.obj", "file://meshes/a.obj",
                                "file://" + (dir_ / "meshes" / "a.obj").string()}) {
    write(arm("    <visual><geometry><mesh filename=\"" + uri + "\"/></geometry></visual>\n"));
    EXPECT_EQ(load(), "") << uri;
  }
  write(arm("    <visual><geometry><mesh filename=\"meshes/missing.obj\"/></geometry></visual>\n"));
  const std::string e = load();
  EXPECT_NE(e.find(file() + ":6:"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

// The public URDFs as published (massless root links, meshes through package://, found above
// the URDF in its own description package).
TEST(PublicUrdf, LoadsWithMeshVisualsResolved) {
  const RobotDescription go1 = loadUrdfDescription(kPublic + "go1_description/urdf/go1.urdf");
  EXPECT_EQ(go1.links[0].name, "base");
  EXPECT_EQ(go1.links[0].mass, 0.0);
  EXPECT_EQ(go1.actuated.size(), 12u);
  int meshes = 0;
  for (const auto& l : go1.links) {
    for (const auto& v : l.visuals) {
      if (v.kind != VisualKind::Mesh) continue;
      ++meshes;
      EXPECT_EQ(fs::path(v.mesh_file).filename(), "depthCamera.dae");
      EXPECT_TRUE(fs::exists(v.mesh_file));
    }
  }
  EXPECT_EQ(meshes, 5);
  const RobotDescription anymal =
      loadUrdfDescription(kPublic + "anymal_b_simple_description/urdf/anymal.urdf");
  EXPECT_EQ(anymal.links[0].name, "base");
  const int shank = anymal.findLink("LF_ADAPTER");
  ASSERT_GE(shank, 0);
  ASSERT_EQ(anymal.links[shank].visuals.size(), 1u);
  EXPECT_EQ(anymal.links[shank].visuals[0].mesh_scale, Eigen::Vector3d::Constant(0.001));
}

// The snapshot draws links with a mesh visual by their visuals (mesh path and scale), all other
// links by their collision shapes.
TEST(PublicUrdf, SnapshotShowsMeshVisualsInsteadOfCollisions) {
  RobotDescription d =
      loadUrdfDescription(kPublic + "anymal_b_simple_description/urdf/anymal.urdf");
  sim::World world;
  sim::Robot robot(world, d, 0, 1);
  std::vector<sim::Shape> shapes;
  robot.appendShapes(shapes);
  int meshes = 0;
  size_t collisions = 0;
  for (const auto& l : d.links) collisions += l.collisions.size();
  for (const auto& s : shapes) {
    if (s.kind != sim::ShapeKind::Mesh) continue;
    ++meshes;
    ASSERT_TRUE(s.mesh_file);
    EXPECT_EQ(fs::path(*s.mesh_file).filename(), "anymal_foot.dae");
    EXPECT_EQ(s.mesh_scale, Eigen::Vector3d::Constant(0.001));
  }
  EXPECT_EQ(meshes, 4);
  // The four adapters' cylinders are replaced by their meshes.
  EXPECT_EQ(shapes.size(), collisions - 4 + 4);
}
