// ebba robot: bring your own robot. `init` writes a robot folder's robot.yaml from a URDF alone
// (legs, feet, stand pose, behavior limits, drives and power, see control/robot_setup.h);
// `check` reports whether a robot folder's stand pose and behavior limits are reachable, its
// mass and its support polygon.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "adaptation/library_config.h"
#include "adaptation/support_polygon.h"
#include "app/cli/cli.h"
#include "control/behavior.h"
#include "control/robot_kinematics.h"
#include "control/robot_setup.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "core/robot_description.h"

namespace fs = std::filesystem;

namespace ebba::app {
namespace {

const char* kUsage =
    "ebba robot init --urdf FILE --out DIR [--stand-height M] [--name NAME] [--force]\n"
    "    writes DIR/robot.yaml for the URDF (run xacro first for .xacro files): legs, feet, a\n"
    "    stand pose with every foot at the stand height, behavior limits and defaults from the\n"
    "    leg geometry and joint limits, drive and power figures; each value commented.\n"
    "ebba robot check --robot DIR|NAME\n"
    "    reachability of the stand pose and of the behavior limits, mass, support polygon;\n"
    "    exit status 2 if a check fails.\n"
    "Both take --package-path DIR[:DIR...] for package:// mesh URIs (also $ROS_PACKAGE_PATH).";

int robotInit(Args& args) {
  const std::string urdf = args.required("urdf");
  const std::string outDir = args.required("out");
  const double height = args.num("stand-height", 0.0);
  const std::string name = args.str("name", "");
  const bool force = args.flag("force");
  args.finish();
  if (height < 0.0 || height > 10.0) {
    throw InputError("robot init: --stand-height must be in (0, 10] m");
  }
  const fs::path yamlPath = fs::path(outDir) / "robot.yaml";
  if (fs::exists(yamlPath) && !force) {
    throw InputError(yamlPath.string(), 0, "exists; give --force to overwrite it");
  }
  RobotDescription d = loadUrdfDescription(urdf);
  d.name = name.empty() ? fs::path(outDir).filename().string() : name;
  if (d.name.empty() || d.name == "." || d.name == "..") d.name = fs::path(urdf).stem().string();
  control::RobotSetupOptions opt;
  opt.stand_height = height;
  control::RobotSetup setup;
  try {
    setup = control::setupRobot(d, opt);
  } catch (const std::invalid_argument& e) {
    throw InputError(urdf, 0, e.what());
  }
  std::error_code ec;
  fs::create_directories(outDir, ec);
  const fs::path absUrdf = fs::absolute(urdf).lexically_normal();
  const fs::path absOut = fs::absolute(outDir).lexically_normal();
  // Relative to the folder when both share more than the file system root, so that the folder
  // and its URDF can move together.
  std::string ref = absUrdf.lexically_relative(absOut).string();
  auto a = absUrdf.begin(), b = absOut.begin();
  int common = 0;
  for (; a != absUrdf.end() && b != absOut.end() && *a == *b; ++a, ++b) ++common;
  if (ref.empty() || common <= 1) ref = absUrdf.string();
  const std::string text = control::robotYaml(setup, ref);
  {
    std::ofstream out(yamlPath);
    out << text;
    if (!out) throw InputError(yamlPath.string(), 0, "cannot write the file");
  }
  // What was written must load: the same checks every command applies.
  const RobotDescription loaded = loadRobotDescription(outDir);
  std::cout << "wrote " << yamlPath.string() << ": " << loaded.legs.size() << " legs (";
  for (size_t i = 0; i < loaded.legs.size(); ++i) {
    std::cout << (i ? ", " : "") << loaded.legs[i].name << " -> "
              << loaded.links[loaded.legs[i].foot_link].name;
  }
  std::cout << "), stand height " << loaded.stand_height << " m, mass " << loaded.totalMass()
            << " kg\n";
  // Its behavior library's configuration, so that the station and `kb` can record for it. An
  // existing one is kept (it may hold the operator's limits) unless --force.
  const fs::path libPath = fs::path(outDir) / "library.yaml";
  if (!fs::exists(libPath) || force) {
    const adaptation::LibraryConfig lib = adaptation::LibraryConfig::derivedFor(loaded);
    std::ofstream out(libPath);
    out << "# Written by ebba robot init from the robot's limits; edit the limits to the robot.\n"
        << lib.toYaml();
    if (!out) throw InputError(libPath.string(), 0, "cannot write the file");
    // And it must load as every command will load it.
    adaptation::LibraryConfig::loadFile(libPath.string());
    std::cout << "wrote " << libPath.string() << ": the behavior library configuration (id "
              << lib.id_prefix << ", derived from the "
              << (loaded.legs.size() >= 6 ? "hexapod" : "quadruped") << "'s)\n";
  }
  for (const auto& n : setup.notes) std::cout << "note: " << n << "\n";
  std::cout << "next: ebba robot check --robot " << outDir << "\n";
  return 0;
}

int robotCheck(Args& args) {
  const std::string dir = args.required("robot");
  args.finish();
  const RobotDescription r = loadRobotDescription(resolveRobotDir(dir));
  const control::BehaviorSchema schema = control::BehaviorSchema::fromRobot(r);
  const control::RobotKinematics kin(r);
  bool ok = true;
  std::cout << std::fixed << std::setprecision(3);
  std::cout << "robot " << r.name << " (" << r.dir << "): " << r.legs.size() << " legs, "
            << r.actuated.size() << " driven joints, mass " << r.totalMass() << " kg\n";
  std::cout << "reachability (IK of every leg, other parameters at their defaults):\n";
  for (const auto& c : control::checkReachability(r, schema)) {
    ok = ok && c.ok;
    std::cout << "  " << (c.ok ? "ok  " : "FAIL") << " " << c.what;
    if (!c.ok) std::cout << " (leg " << c.worst_leg << " misses by " << c.worst_error_m << " m)";
    std::cout << "\n";
  }
  // Support polygon of the stand pose, on the ground below the base (level body).
  const std::vector<Eigen::Vector3d> feet = kin.footPositions(r.stand_pose);
  adaptation::SupportPolygon poly;
  poly.build(feet);
  const Eigen::Vector3d com = kin.centerOfMass(r.stand_pose);
  const double ssm = poly.staticMargin(com.head<2>());
  double area = 0.0;
  for (int i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = poly.vertex(i);
    const Eigen::Vector3d& b = poly.vertex((i + 1) % poly.size());
    area += 0.5 * (a.x() * b.y() - b.x() * a.y());
  }
  std::cout << "support polygon of the stand pose: " << poly.size() << " corners, area " << area
            << " m^2, static stability margin " << ssm << " m (COM at " << com.x() << ", "
            << com.y() << ", " << com.z() << " m in the base frame)\n";
  if (!(ssm > 0.0)) {
    ok = false;
    std::cout << "  FAIL the centre of mass is not inside the support polygon\n";
  }
  std::cout << "feet in the stand pose (base frame, m):\n";
  for (size_t i = 0; i < feet.size(); ++i) {
    std::cout << "  " << r.legs[i].name << ": " << feet[i].x() << " " << feet[i].y() << " "
              << feet[i].z() << "\n";
  }
  std::cout << (ok ? "all checks passed\n" : "some checks failed\n");
  return ok ? 0 : 2;
}

int cmdRobot(const std::vector<std::string>& argv) {
  if (argv.empty()) throw InputError("robot: expected a subcommand: init or check");
  const std::string sub = argv[0];
  Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), "robot " + sub);
  if (sub == "init") return robotInit(args);
  if (sub == "check") return robotCheck(args);
  throw InputError("robot: unknown subcommand '" + sub + "' (init, check)");
}

}  // namespace

EBBA_COMMAND("robot", "bring your own robot: robot.yaml from a URDF, and its checks", kUsage,
             cmdRobot);

}  // namespace ebba::app
