// `ebba record`: a scripted operator's experiences land in the library with every column
// filled, and a SIGKILL during recording loses at most the cycle in progress.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "adaptation/knowledge_base.h"
#include "core/resources.h"

namespace fs = std::filesystem;
using namespace ebba::adaptation;

namespace {

std::string tempLibrary(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / name;
  fs::remove(p);
  fs::remove(p.string() + "-wal");
  fs::remove(p.string() + "-shm");
  return p.string();
}

ExperienceFilter simSetup() {
  ExperienceFilter f;
  f.setup = "sim";
  return f;
}

}  // namespace

TEST(Record, TwoMinutesOnDrcFillEveryColumn) {
  const std::string lib = tempLibrary("ebba_record_drc.ebba");
  // The shipped schedule (resources/schedules/drc_operator.yaml) runs up to 200 s; two minutes
  // of the same kind are enough here.
  const std::string shortSchedule = (fs::temp_directory_path() / "ebba_drc_120.yaml").string();
  {
    FILE* f = std::fopen(shortSchedule.c_str(), "w");
    std::fprintf(f,
                 "drive: follow-path\nmax_velocity: 0.1\nduration_s: 120\nchanges:\n"
                 "  - {at_path_m: 1.0, preset: %s/behaviors/hexapod_climb.yaml}\n"
                 "  - {at_path_m: 7.0, behavior: {step_base_y: 0.9}}\n",
                 ebba::resourceRoot().c_str());
    std::fclose(f);
  }
  const std::string run = std::string(EBBA_CLI) + " record --robot hexapod --track drc --library " +
                          lib + " --operator alice --schedule " + shortSchedule +
                          " --seed 1 > /dev/null";
  ASSERT_EQ(std::system(run.c_str()), 0) << run;
  BehaviorLibrary l = BehaviorLibrary::open(lib, "hexapod");
  const auto es = l.experiences(simSetup());
  ASSERT_GE(es.size(), 10u);
  for (const auto& e : es) {
    for (double v : e.b.values) EXPECT_TRUE(std::isfinite(v));
    for (double v : e.z) EXPECT_TRUE(std::isfinite(v));
    for (double v : e.p) EXPECT_TRUE(std::isfinite(v));
    EXPECT_EQ(e.robot, "hexapod");
    EXPECT_EQ(e.setup, "sim");
    EXPECT_EQ(e.action, "walk");
    EXPECT_EQ(e.motion_controller, "cpg");
    EXPECT_EQ(e.operator_name, "alice");
    EXPECT_EQ(e.track, "drc");
    EXPECT_FALSE(e.session.empty());
    EXPECT_TRUE(isIsoUtc(e.wall_time)) << e.wall_time;
    EXPECT_GT(e.sim_time, 0.0);
    EXPECT_GT(e.cycle_duration, 1.0);
  }
  // More than one behavior, and the climbing context was seen.
  EXPECT_GE(l.stats(simSetup()).behaviors, 2);
  double maxSlope = 0.0;
  for (const auto& e : es) maxSlope = std::max(maxSlope, std::fabs(e.z[0]));
  EXPECT_GT(maxSlope, 3.0);
}

TEST(Record, SigkillLosesAtMostTheCycleInProgress) {
  const std::string lib = tempLibrary("ebba_record_kill.ebba");
  const std::string schedule = (fs::temp_directory_path() / "ebba_flat_walk.yaml").string();
  {
    FILE* f = std::fopen(schedule.c_str(), "w");
    std::fprintf(f, "drive: velocity\nvelocity: [0.1, 0, 0]\nduration_s: 300\n");
    std::fclose(f);
  }
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(fds[1], 1);
    close(fds[0]);
    execl(EBBA_CLI, EBBA_CLI, "record", "--robot", "hexapod", "--track", "flat", "--library",
          lib.c_str(), "--operator", "bob", "--schedule", schedule.c_str(), nullptr);
    _exit(127);
  }
  close(fds[1]);
  // Read the printed experiences; kill after the fifth, in the middle of the next cycle.
  FILE* out = fdopen(fds[0], "r");
  char line[4096];
  int printed = 0;
  while (printed < 5 && std::fgets(line, sizeof line, out)) {
    if (std::string(line).rfind("experience ", 0) == 0) ++printed;
  }
  usleep(300 * 1000);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_EQ(printed, 5);
  // What it printed before it died (however fast it walked in the 300 ms): the pipe holds it.
  while (std::fgets(line, sizeof line, out)) {
    if (std::string(line).rfind("experience ", 0) == 0) ++printed;
  }
  std::fclose(out);
  BehaviorLibrary l = BehaviorLibrary::open(lib, "hexapod");
  EXPECT_EQ(l.integrityCheck(), "ok");
  const auto n = l.experienceCount(simSetup());
  EXPECT_GE(n, printed);      // everything printed was stored
  EXPECT_LE(n, printed + 1);  // at most the cycle in progress beyond that
}
