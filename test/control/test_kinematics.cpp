// LegChain and RobotKinematics on the two shipped robots: FK against RobotDescription, the
// analytic Jacobian against finite differences, IK accuracy, success rates, joint limits,
// continuity, unreachable targets, and the COM of eq. 3.5.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "control/leg_chain.h"
#include "control/robot_kinematics.h"
#include "core/resources.h"
#include "core/robot_description.h"

namespace {

using ebba::RobotDescription;
using ebba::control::IkOptions;
using ebba::control::IkResult;
using ebba::control::LegChain;
using ebba::control::RobotKinematics;

const RobotDescription& robot(const std::string& name) {
  static const RobotDescription hexapod =
      ebba::loadRobotDescription(ebba::resolveRobotDir("hexapod"));
  static const RobotDescription quadruped =
      ebba::loadRobotDescription(ebba::resolveRobotDir("quadruped"));
  return name == "hexapod" ? hexapod : quadruped;
}

// Uniform joint angles within the limits of a leg.
Eigen::VectorXd randomLegAngles(const LegChain& c, std::mt19937& rng) {
  Eigen::VectorXd q(c.dof());
  for (int i = 0; i < c.dof(); ++i) {
    std::uniform_real_distribution<double> u(c.lower()[i], c.upper()[i]);
    q[i] = u(rng);
  }
  return q;
}

std::vector<double> randomFullAngles(const RobotDescription& r, std::mt19937& rng) {
  std::vector<double> q(r.actuated.size());
  for (size_t i = 0; i < q.size(); ++i) {
    const ebba::JointSpec& j = r.joints[r.actuated[i]];
    std::uniform_real_distribution<double> u(j.lower, j.upper);
    q[i] = u(rng);
  }
  return q;
}

class Kinematics : public ::testing::TestWithParam<std::string> {
 protected:
  const RobotDescription& r() const { return robot(GetParam()); }
};

TEST_P(Kinematics, ForwardKinematicsMatchesLinkPoses) {
  const RobotKinematics kin(r());
  ASSERT_EQ(kin.legCount(), static_cast<int>(r().legs.size()));
  std::mt19937 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<double> q = randomFullAngles(r(), rng);
    const std::vector<Eigen::Isometry3d> poses = r().linkPoses(q);
    const std::vector<Eigen::Vector3d> feet = kin.footPositions(q);
    for (int l = 0; l < kin.legCount(); ++l) {
      const Eigen::Vector3d ref = poses[r().legs[l].foot_link].translation();
      ASSERT_LT((feet[l] - ref).norm(), 1e-12) << "leg " << l << " trial " << trial;
      ASSERT_LT((kin.leg(l).footPosition(kin.legJoints(l, q)) - ref).norm(), 1e-12);
    }
  }
}

TEST_P(Kinematics, StandPoseFeetMatchTheRobotReadme) {
  const RobotKinematics kin(r());
  const std::vector<Eigen::Vector3d> feet = kin.footPositions(kin.standPose());
  for (const Eigen::Vector3d& f : feet) {
    EXPECT_NEAR(f.z(), -(r().stand_height - kin.leg(0).footRadius()), 1e-3);
  }
  if (GetParam() == "hexapod") {
    EXPECT_LT((feet[0] - Eigen::Vector3d(0.35, 0.41, -0.2)).norm(), 1e-3);
    EXPECT_LT((feet[3] - Eigen::Vector3d(0.0, -0.45, -0.2)).norm(), 1e-3);
  } else {
    EXPECT_LT((feet[0] - Eigen::Vector3d(0.275, 0.18, -0.395)).norm(), 1e-3);
    EXPECT_LT((feet[3] - Eigen::Vector3d(-0.275, -0.18, -0.395)).norm(), 1e-3);
  }
}

TEST_P(Kinematics, IndexMapsRoundTrip) {
  const RobotKinematics kin(r());
  EXPECT_EQ(kin.dof(), static_cast<int>(r().actuated.size()));
  std::vector<bool> seen(kin.dof(), false);
  for (int l = 0; l < kin.legCount(); ++l) {
    ASSERT_EQ(kin.leg(l).dof(), static_cast<int>(r().legs[l].joints.size()));
    for (int k = 0; k < kin.leg(l).dof(); ++k) {
      const int a = kin.fullIndex(l, k);
      EXPECT_EQ(r().actuated[a], r().legs[l].joints[k]);
      EXPECT_EQ(kin.legOfFullIndex(a), l);
      EXPECT_EQ(kin.jointInLegOfFullIndex(a), k);
      EXPECT_FALSE(seen[a]);
      seen[a] = true;
    }
  }
  std::vector<double> q(kin.dof(), 0.0);
  kin.setLegJoints(1, Eigen::VectorXd::LinSpaced(kin.leg(1).dof(), 1, 4), q);
  EXPECT_TRUE(kin.legJoints(1, q).isApprox(Eigen::VectorXd::LinSpaced(kin.leg(1).dof(), 1, 4)));
  EXPECT_EQ(kin.legJoints(0, q).norm(), 0.0);
}

TEST_P(Kinematics, JacobianMatchesFiniteDifferences) {
  const RobotKinematics kin(r());
  std::mt19937 rng(2);
  const double h = 1e-6;
  for (int l = 0; l < kin.legCount(); ++l) {
    const LegChain& c = kin.leg(l);
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = randomLegAngles(c, rng);
      const Eigen::Matrix3Xd J = c.jacobian(q);
      ASSERT_EQ(J.cols(), c.dof());
      for (int i = 0; i < c.dof(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const Eigen::Vector3d fd = (c.footPosition(qp) - c.footPosition(qm)) / (2 * h);
        ASSERT_LT((J.col(i) - fd).norm(), 1e-8) << "leg " << l << " joint " << i;
      }
    }
  }
}

// Targets reachable by construction (FK of random angles within the limits), IK from a cold
// start at the stand pose.
TEST_P(Kinematics, InverseReachesRandomReachableTargetsColdStart) {
  const RobotKinematics kin(r());
  std::mt19937 rng(3);
  const int n = 1000;
  int total_ok = 0, total = 0;
  for (int l = 0; l < kin.legCount(); ++l) {
    const LegChain& c = kin.leg(l);
    int ok = 0;
    double iterations = 0;
    for (int trial = 0; trial < n; ++trial) {
      const Eigen::Vector3d target = c.footPosition(randomLegAngles(c, rng));
      const IkResult res = c.inverse(target, c.standPose());
      ASSERT_TRUE(c.withinLimits(res.q)) << res.q.transpose();
      ASSERT_TRUE(res.q.allFinite());
      const double err = (c.footPosition(res.q) - target).norm();
      EXPECT_NEAR(err, res.error, 1e-12);
      if (res.converged) {
        ASSERT_LT(err, 1e-3);
        ++ok;
      }
      iterations += res.iterations;
    }
    const double rate = double(ok) / n;
    std::cout << "[ rate     ] " << GetParam() << " leg " << c.name() << ": " << 100.0 * rate
              << " % of " << n << " random reachable targets (cold start), mean iterations "
              << iterations / n << "\n";
    EXPECT_GE(rate, 0.95) << "leg " << c.name();
    total_ok += ok;
    total += n;
  }
  RecordProperty("random_success_rate", std::to_string(double(total_ok) / total));
}

// The same with restarts: the failures above are seeds in the wrong basin (e.g. a foot behind
// the hexapod's coxa axis needs the coxa on the other side), which fixed restart seeds fix.
TEST_P(Kinematics, InverseWithRestartsReachesAlmostAllRandomTargets) {
  const RobotKinematics kin(r());
  std::mt19937 rng(3);
  IkOptions options;
  options.restarts = 4;
  const int n = 1000;
  for (int l = 0; l < kin.legCount(); ++l) {
    const LegChain& c = kin.leg(l);
    int ok = 0;
    for (int trial = 0; trial < n; ++trial) {
      const Eigen::Vector3d target = c.footPosition(randomLegAngles(c, rng));
      const IkResult res = c.inverse(target, c.standPose(), options);
      ASSERT_TRUE(c.withinLimits(res.q));
      if (res.converged && (c.footPosition(res.q) - target).norm() < 1e-3) ++ok;
    }
    std::cout << "[ rate     ] " << GetParam() << " leg " << c.name() << ": " << 100.0 * ok / n
              << " % with 4 restarts\n";
    EXPECT_GE(double(ok) / n, 0.99) << "leg " << c.name();
  }
}

// A grid of targets around each stand foot position, +-(0.1, 0.1, 0.08) m, cold start from
// the stand pose: all must converge. Points beyond the leg's reach (farther from the leg's first
// joint than the largest distance FK of random angles ever reached, minus 1.5 cm) are skipped:
// with the quadruped's nearly stretched stand pose the lower corners of the box lie outside.
TEST_P(Kinematics, InverseConvergesOnGridAroundStandPose) {
  const RobotKinematics kin(r());
  const std::vector<Eigen::Isometry3d> poses = r().linkPoses(r().stand_pose);
  std::mt19937 rng(4);
  int skipped = 0, solved = 0;
  for (int l = 0; l < kin.legCount(); ++l) {
    const LegChain& c = kin.leg(l);
    const Eigen::Vector3d o1 = poses[r().joints[c.jointIndices()[0]].child_link].translation();
    double reach = 0.0;
    for (int i = 0; i < 20000; ++i) {
      reach = std::max(reach, (c.footPosition(randomLegAngles(c, rng)) - o1).norm());
    }
    const Eigen::Vector3d stand = c.footPosition(c.standPose());
    for (int ix = -5; ix <= 5; ++ix) {
      for (int iy = -5; iy <= 5; ++iy) {
        for (int iz = -4; iz <= 4; ++iz) {
          const Eigen::Vector3d target = stand + Eigen::Vector3d(0.02 * ix, 0.02 * iy, 0.02 * iz);
          if ((target - o1).norm() > reach - 0.015) {
            ++skipped;
            continue;
          }
          const IkResult res = c.inverse(target, c.standPose());
          ASSERT_TRUE(res.converged) << GetParam() << " leg " << c.name() << " offset (" << ix
                                     << ", " << iy << ", " << iz << ") x 2 cm, error " << res.error;
          ASSERT_LT((c.footPosition(res.q) - target).norm(), 1e-3);
          ASSERT_TRUE(c.withinLimits(res.q));
          ++solved;
        }
      }
    }
  }
  std::cout << "[ grid     ] " << GetParam() << ": " << solved << " grid targets solved, "
            << skipped << " beyond reach skipped\n";
  EXPECT_GT(solved, skipped);
}

// Straight 10 cm lines near the stand foot position in 1 mm steps, warm-started: every step
// converges and no joint moves more than 0.05 rad between steps (no branch switches).
TEST_P(Kinematics, WarmStartedInverseIsContinuousAlongLines) {
  const RobotKinematics kin(r());
  const std::vector<Eigen::Vector3d> dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0},
                                             {0, 0, 1}, {0, 0, -1}, {1, 1, 1}, {-1, 1, -1}};
  double worst = 0.0;
  for (int l = 0; l < kin.legCount(); ++l) {
    const LegChain& c = kin.leg(l);
    for (Eigen::Vector3d d : dirs) {
      d.normalize();
      // Lines centred 3 cm above the stand foot, so that the downward ones stay within the
      // quadruped's reach (its stand pose is only 4.5 cm short of the stretched leg).
      const Eigen::Vector3d start =
          c.footPosition(c.standPose()) + Eigen::Vector3d(0, 0, 0.03) - 0.05 * d;
      Eigen::VectorXd q = c.inverse(start, c.standPose()).q;
      for (int s = 1; s <= 100; ++s) {
        const Eigen::Vector3d target = start + d * (0.001 * s);
        const IkResult res = c.inverse(target, q);
        ASSERT_TRUE(res.converged) << "leg " << c.name() << " step " << s;
        const double jump = (res.q - q).lpNorm<Eigen::Infinity>();
        worst = std::max(worst, jump);
        ASSERT_LT(jump, 0.05) << "leg " << c.name() << " step " << s << " dir " << d.transpose();
        q = res.q;
      }
    }
  }
  std::cout << "[ continuity ] " << GetParam() << ": largest joint step per mm " << worst
            << " rad\n";
}

// Redundancy is resolved by the preferred posture, not by the history: a target reached along a
// warm-started path and from a cold start gives the same angles.
TEST_P(Kinematics, SolutionDoesNotDependOnThePath) {
  const RobotKinematics kin(r());
  const LegChain& c = kin.leg(0);
  const Eigen::Vector3d stand = c.footPosition(c.standPose());
  const Eigen::Vector3d goal = stand + Eigen::Vector3d(0.06, -0.04, 0.05);
  Eigen::VectorXd q = c.standPose();
  for (int s = 1; s <= 50; ++s) {
    const Eigen::Vector3d t = stand + Eigen::Vector3d(0.06 * std::sin(0.1 * s), 0.0, 0.02);
    q = c.inverse(t, q).q;
  }
  const IkResult a = c.inverse(goal, q), b = c.inverse(goal, c.standPose());
  ASSERT_TRUE(a.converged && b.converged);
  EXPECT_LT((a.q - b.q).lpNorm<Eigen::Infinity>(), 1e-3);
  const IkResult again = c.inverse(goal, c.standPose());
  EXPECT_EQ(again.q, b.q);  // deterministic
}

TEST_P(Kinematics, StandPoseIsItsOwnSolution) {
  const RobotKinematics kin(r());
  for (int l = 0; l < kin.legCount(); ++l) {
    const LegChain& c = kin.leg(l);
    const IkResult res = c.inverse(c.footPosition(c.standPose()), c.standPose());
    EXPECT_TRUE(res.converged);
    EXPECT_LT((res.q - c.standPose()).lpNorm<Eigen::Infinity>(), 1e-9);
    EXPECT_EQ(res.iterations, 0);
  }
}

TEST_P(Kinematics, UnreachableTargetGivesClosestPoint) {
  const RobotKinematics kin(r());
  std::mt19937 rng(5);
  for (int l = 0; l < kin.legCount(); ++l) {
    const LegChain& c = kin.leg(l);
    const Eigen::Vector3d stand = c.footPosition(c.standPose());
    // Far outside, sideways and below.
    const Eigen::Vector3d out(0.0, stand.y() > 0 ? 1.0 : -1.0, -0.3);
    const std::vector<Eigen::Vector3d> targets = {stand + 3.0 * out,
                                                  stand + Eigen::Vector3d(0, 0, -0.5)};
    for (const Eigen::Vector3d& t : targets) {
      IkResult res;
      ASSERT_NO_THROW(res = c.inverse(t, c.standPose()));
      EXPECT_FALSE(res.converged);
      ASSERT_TRUE(res.q.allFinite());
      ASSERT_TRUE(std::isfinite(res.error));
      ASSERT_TRUE(c.withinLimits(res.q));
      EXPECT_NEAR(res.error, (c.footPosition(res.q) - t).norm(), 1e-12);
      // No sampled reachable point is noticeably closer.
      double closest = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 20000; ++i) {
        closest = std::min(closest, (c.footPosition(randomLegAngles(c, rng)) - t).norm());
      }
      EXPECT_LT(res.error, closest + 1e-3) << "leg " << c.name() << " target " << t.transpose();
    }
  }
}

TEST_P(Kinematics, BadInputGivesNoNan) {
  const RobotKinematics kin(r());
  const LegChain& c = kin.leg(0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  IkResult res = c.inverse(Eigen::Vector3d(nan, 0, 0), c.standPose());
  EXPECT_FALSE(res.converged);
  EXPECT_TRUE(res.q.allFinite());
  Eigen::VectorXd seed = c.standPose();
  seed[1] = nan;
  res = c.inverse(c.footPosition(c.standPose()), seed);
  EXPECT_TRUE(res.converged);
  EXPECT_TRUE(res.q.allFinite());
  res = c.inverse(c.footPosition(c.standPose()), Eigen::VectorXd(1));  // wrong size: preferred
  EXPECT_TRUE(res.converged);
  EXPECT_THROW(LegChain(r(), 99), std::out_of_range);
}

TEST_P(Kinematics, RobotInverseWritesEveryLegIntoTheFullVector) {
  const RobotKinematics kin(r());
  std::vector<Eigen::Vector3d> targets = kin.footPositions(kin.standPose());
  for (size_t l = 0; l < targets.size(); ++l) {
    targets[l] += Eigen::Vector3d(0.03 * std::cos(double(l)), 0.02, 0.04);
  }
  std::vector<double> q = kin.standPose();
  std::vector<IkResult> results;
  EXPECT_TRUE(kin.inverse(targets, q, IkOptions{}, &results));
  ASSERT_EQ(results.size(), targets.size());
  const std::vector<Eigen::Vector3d> feet = kin.footPositions(q);
  for (size_t l = 0; l < targets.size(); ++l) {
    EXPECT_TRUE(results[l].converged);
    EXPECT_LT((feet[l] - targets[l]).norm(), 1e-4);
  }
  std::vector<double> empty;
  EXPECT_TRUE(kin.inverse(kin.footPositions(kin.standPose()), empty));  // seed = stand pose
  ASSERT_EQ(static_cast<int>(empty.size()), kin.dof());
  EXPECT_THROW(kin.inverse({}, q), std::invalid_argument);
}

// Eq. 3.5 against a hand computation: the mass-weighted sum of the link COMs placed by
// RobotDescription::linkPoses, and the COM heights derived in resources/robots/README.md.
TEST_P(Kinematics, CenterOfMassOfStandPose) {
  const RobotKinematics kin(r());
  const std::vector<Eigen::Isometry3d> poses = r().linkPoses(r().stand_pose);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (size_t i = 0; i < r().links.size(); ++i) {
    sum += r().links[i].mass * (poses[i] * r().links[i].com);
    mass += r().links[i].mass;
  }
  const Eigen::Vector3d com = kin.centerOfMass(r().stand_pose);
  EXPECT_LT((com - sum / mass).norm(), 1e-12);
  EXPECT_NEAR(kin.totalMass(), r().totalMass(), 1e-12);
  // The shipped robots are left/right and front/rear symmetric in the stand pose: the COM sits
  // under the body centre, a little below it because the legs hang down.
  EXPECT_NEAR(com.x(), 0.0, 1e-6);
  EXPECT_NEAR(com.y(), 0.0, 1e-6);
  EXPECT_NEAR(com.z(), GetParam() == "hexapod" ? -0.006 : -0.066, 1e-3);

  // Lifting one leg moves the COM toward it.
  std::vector<double> q = r().stand_pose;
  q[kin.fullIndex(0, 1)] += GetParam() == "hexapod" ? 0.5 : -0.5;  // femur up / hip forward
  const Eigen::Vector3d moved = kin.centerOfMass(q);
  EXPECT_GT((moved - com).norm(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, Kinematics, ::testing::Values("hexapod", "quadruped"),
                         [](const auto& info) { return info.param; });

}  // namespace
