// ebba bench collisions: the cost of mesh collisions. The quadruped stands with its four sphere
// feet (radius 25 mm) replaced by ball meshes of 8 * 4^L triangles, simulated as ODE trimeshes,
// as their convex hulls and as their bounding boxes (robot.yaml collision_meshes), each timed
// interleaved against the shipped sphere-footed robot on flat and outdoor: CPU microseconds per
// physics step, --reps times, median [min, max] of the ratio per repetition.
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>

#include "app/cli/bench_stats.h"
#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/station/scenario.h"
#include "core/input_error.h"
#include "core/mesh_file.h"
#include "core/resources.h"
#include "core/text.h"
#include "sim/simulation.h"

namespace ebba::app {
namespace {

namespace fs = std::filesystem;

// The shipped quadruped with ball-mesh feet in `dir`, colliding as `mode`.
void writeMeshFootQuadruped(const fs::path& dir, const std::string& mode, int levels) {
  const fs::path src = fs::path(resolveRobotDir("quadruped"));
  fs::create_directories(dir / "meshes");
  const std::regex foot(R"((<collision>\s*<origin[^>]*>\s*<geometry>\s*)<sphere radius="0.025"/>)");
  std::ofstream(dir / "robot.urdf") << std::regex_replace(
      readWholeFile((src / "robot.urdf").string()), foot, "$1<mesh filename=\"meshes/ball.obj\"/>");
  std::ofstream(dir / "robot.yaml")
      << readWholeFile((src / "robot.yaml").string()) << "collision_meshes: " << mode << "\n";
  writeObj(ballMesh(0.025, levels), (dir / "meshes" / "ball.obj").string());
}

int benchCollisions(const std::vector<std::string>& argv) {
  Args args(argv, "bench collisions");
  const double seconds = args.num("seconds", 3.0, 0.01, 3600.0);
  const long long reps = args.integer("reps", 5, 1, 1000);
  const long long levels = args.integer("levels", 2, 0, 6);
  const PhysicsChoice choice = physicsArgs(args, "bench collisions");
  const bool json = args.flag("json");
  args.finish();
  const fs::path tmp =
      fs::temp_directory_path() / ("ebba_bench_collisions_" + std::to_string(::getpid()));
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } cleanup{tmp};
  const int triangles = 8 << (2 * static_cast<int>(levels));
  // The mesh-footed robots are the quadruped with other feet: its physics for every side.
  const sim::PhysicsParams physics =
      choice.forRobot(*loadScenario("quadruped", "flat").robot, "bench collisions");
  nlohmann::json rows = nlohmann::json::array();
  if (!json) {
    std::printf(
        "quadruped standing, feet: balls of %d triangles against spheres; CPU us per %g s "
        "step, %lld interleaved repetitions, median [min, max]\n",
        triangles, physics.step_s, reps);
    std::printf("%-12s %-8s %24s %24s %22s\n", "feet", "track", "mesh_us", "sphere_us", "ratio");
  }
  for (const std::string mode : {"trimesh", "convex_hull", "box"}) {
    writeMeshFootQuadruped(tmp / mode, mode, static_cast<int>(levels));
    for (const std::string track : {"flat", "outdoor"}) {
      const Scenario mesh = loadScenario((tmp / mode).string(), track);
      const Scenario sphere = loadScenario("quadruped", track);
      const AbResult r = interleaved(
          static_cast<int>(reps), [&] { return standingUsPerStep(mesh, physics, seconds); },
          [&] { return standingUsPerStep(sphere, physics, seconds); });
      rows.push_back({{"feet", mode},
                      {"track", track},
                      {"triangles", triangles},
                      {"mesh_us_per_step", spreadJson(r.aSpread())},
                      {"sphere_us_per_step", spreadJson(r.bSpread())},
                      {"ratio", spreadJson(r.ratioSpread())}});
      if (!json) {
        std::printf("%-12s %-8s %24s %24s %22s\n", mode.c_str(), track.c_str(),
                    spreadText(r.aSpread(), 2).c_str(), spreadText(r.bSpread(), 2).c_str(),
                    spreadText(r.ratioSpread(), 3).c_str());
        std::fflush(stdout);
      }
    }
  }
  if (json) std::cout << rows.dump(2) << std::endl;
  return 0;
}

}  // namespace

EBBA_BENCH("collisions",
           "mesh collisions (trimesh, convex_hull, box) of ball-mesh feet against sphere feet, the "
           "quadruped standing on flat and outdoor, interleaved [--seconds S=3] [--reps N=5] "
           "[--levels L=2: 8*4^L triangles] [PHYSICS] [--json]",
           benchCollisions);

}  // namespace ebba::app
