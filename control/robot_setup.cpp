#include "control/robot_setup.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "control/gait_generator.h"
#include "control/leg_chain.h"
#include "control/robot_kinematics.h"

namespace ebba::control {

namespace {

constexpr double kG = 9.81;

std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s << std::setprecision(digits) << (std::fabs(v) < 1e-12 ? 0.0 : v);
  return s.str();
}

// Links rigidly attached to the root (through fixed joints only): the robot's body.
std::vector<bool> bodyGroup(const RobotDescription& r) {
  std::vector<bool> in(r.links.size(), false);
  for (size_t l = 0; l < r.links.size(); ++l) {
    const int pj = r.links[l].parent_joint;
    in[l] = pj < 0 || (!r.joints[pj].actuated() && in[r.joints[pj].parent_link]);
  }
  return in;
}

// Lowest point (z) of a collision shape at pose t.
double lowestPoint(const CollisionSpec& c, const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& R = t.linear();
  const double z = t.translation().z();
  switch (c.kind) {
    case CollisionKind::Box:
      return z - 0.5 * (std::fabs(R(2, 0)) * c.size.x() + std::fabs(R(2, 1)) * c.size.y() +
                        std::fabs(R(2, 2)) * c.size.z());
    case CollisionKind::Sphere:
      return z - c.size.x();
    case CollisionKind::Cylinder: {
      const double a = std::fabs(R(2, 2));
      return z - (0.5 * c.size.y() * a + c.size.x() * std::sqrt(std::max(0.0, 1.0 - a * a)));
    }
    case CollisionKind::Capsule:
      return z - (0.5 * c.size.y() * std::fabs(R(2, 2)) + c.size.x());
    case CollisionKind::Mesh: {
      double lowest = z;
      if (c.mesh) {
        lowest = INFINITY;
        for (const auto& v : c.mesh->vertices) lowest = std::min(lowest, (t * v).z());
      }
      return lowest;
    }
  }
  return z;
}

bool hasSphere(const LinkSpec& l) {
  return std::any_of(l.collisions.begin(), l.collisions.end(),
                     [](const CollisionSpec& c) { return c.kind == CollisionKind::Sphere; });
}

// A chain leaving the body: the actuated joints from the body to its end link.
struct Candidate {
  int first_joint = -1;
  int foot = -1;
  std::vector<int> joints;
  Eigen::Vector3d hip = Eigen::Vector3d::Zero();  // first joint's origin, base frame, q = 0
};

// The end link of the chain that starts at joint j: the leaf reached through the most driven
// joints; among those one with a sphere collision (a foot), then the lowest at q = 0.
Candidate chainFrom(const RobotDescription& r, int j, const std::vector<Eigen::Isometry3d>& p0) {
  Candidate c;
  c.first_joint = j;
  int bestCount = -1;
  bool bestSphere = false;
  double bestZ = 0.0;
  std::function<void(int, int)> visit = [&](int link, int count) {
    if (r.links[link].child_joints.empty()) {
      const bool sphere = hasSphere(r.links[link]);
      const double z = p0[link].translation().z();
      const bool better = count > bestCount || (count == bestCount && sphere && !bestSphere) ||
                          (count == bestCount && sphere == bestSphere && z < bestZ - 1e-9);
      if (better) {
        bestCount = count;
        bestSphere = sphere;
        bestZ = z;
        c.foot = link;
      }
      return;
    }
    for (int cj : r.links[link].child_joints) {
      visit(r.joints[cj].child_link, count + (r.joints[cj].actuated() ? 1 : 0));
    }
  };
  visit(r.joints[j].child_link, 1);
  for (int l = c.foot; l >= 0 && r.links[l].parent_joint >= 0;) {
    const int pj = r.links[l].parent_joint;
    if (r.joints[pj].actuated()) c.joints.insert(c.joints.begin(), pj);
    if (pj == j) break;
    l = r.joints[pj].parent_link;
  }
  const int parent = r.joints[j].parent_link;
  c.hip = (p0[parent] * r.joints[j].origin).translation();
  return c;
}

// Sum of the chain's offsets from its first joint to the foot point: the leg's length scale.
double legLength(const RobotDescription& r, const Candidate& c) {
  double len = 0.0;
  for (int l = c.foot; l >= 0;) {
    const int pj = r.links[l].parent_joint;
    if (pj < 0 || pj == c.first_joint) break;
    len += r.joints[pj].origin.translation().norm();
    l = r.joints[pj].parent_link;
  }
  return len;
}

double clampToRange(double v, double lo, double hi) {
  return std::min(std::max(v, lo), hi);
}

// The configurations a behavior asks of the legs: foot points in the base frame. `stand` are the
// stand feet, sx/sy each leg's place in the basic stance (PostureController).
struct Stance {
  std::vector<Eigen::Vector3d> feet;
  std::vector<int> sx, sy;
  double base_x = 0.0, base_y = 0.0, height = 0.0;
};

struct Pose {  // deviations from the stand, as the behavior parameters express them
  double base_x = 0.0, base_y = 0.0, height = 0.0;  // absolute (0 = stand value)
  double shift_x = 0.0, shift_y = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  double step_x = 0.0, step_y = 0.0, turn = 0.0;  // signed half steps (foot offset)
  double lift = 0.0;
};

std::vector<Eigen::Vector3d> targets(const Stance& s, const Pose& p) {
  const double bx = p.base_x > 0 ? p.base_x : s.base_x;
  const double by = p.base_y > 0 ? p.base_y : s.base_y;
  const double h = p.height > 0 ? p.height : s.height;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(p.pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(p.roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  std::vector<Eigen::Vector3d> out(s.feet.size());
  for (size_t i = 0; i < s.feet.size(); ++i) {
    Eigen::Vector3d f = s.feet[i];
    f.x() += 0.5 * s.sx[i] * (bx - s.base_x);
    f.y() += 0.5 * s.sy[i] * (by - s.base_y);
    const double c = std::cos(p.turn), sn = std::sin(p.turn);
    f = Eigen::Vector3d(c * f.x() - sn * f.y(), sn * f.x() + c * f.y(), f.z());
    f += Eigen::Vector3d(p.step_x - p.shift_x, p.step_y - p.shift_y, p.lift - (h - s.height));
    out[i] = R.transpose() * f;
  }
  return out;
}

// IK of every leg from the stand pose; the largest miss and its leg.
double worstMiss(const RobotKinematics& kin, const std::vector<Eigen::Vector3d>& t, int* leg) {
  std::vector<double> q = kin.standPose();
  std::vector<IkResult> res;
  IkOptions o;
  o.restarts = 4;
  kin.inverse(t, q, o, &res);
  double worst = 0.0;
  for (size_t i = 0; i < res.size(); ++i) {
    const double e = res[i].converged ? 0.0 : std::max(res[i].error, 1e-4);
    if (e > worst) {
      worst = e;
      if (leg) *leg = static_cast<int>(i);
    }
  }
  return worst;
}

bool reachable(const RobotKinematics& kin, const Stance& s, const std::vector<Pose>& poses) {
  for (const Pose& p : poses) {
    if (worstMiss(kin, targets(s, p), nullptr) > 0.0) return false;
  }
  return true;
}

// Largest a in [0, cap] for which every pose made by make(+a) and make(-a) is reachable
// (bisection; the reachable set of a leg is connected around the stand pose).
double largestReachable(const RobotKinematics& kin, const Stance& s, double cap,
                        const std::function<std::vector<Pose>(double)>& make) {
  if (reachable(kin, s, make(cap))) return cap;
  double lo = 0.0, hi = cap;
  for (int it = 0; it < 14; ++it) {
    const double mid = 0.5 * (lo + hi);
    (reachable(kin, s, make(mid)) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

RobotSetup setupRobot(const RobotDescription& urdf, const RobotSetupOptions& options) {
  RobotSetup out;
  RobotDescription& r = out.robot;
  r = urdf;
  r.base_link = 0;
  r.legs.clear();
  const size_t na = r.actuated.size();
  const std::vector<Eigen::Isometry3d> p0 = r.linkPoses(std::vector<double>(na, 0.0));
  const std::vector<bool> body = bodyGroup(r);

  // The body's lowest point: the legs must reach below it.
  double bodyBottom = 0.0;
  for (size_t l = 0; l < r.links.size(); ++l) {
    if (!body[l]) continue;
    for (const auto& c : r.links[l].collisions) {
      bodyBottom = std::min(bodyBottom, lowestPoint(c, p0[l] * c.origin));
    }
  }

  // Preferred posture of the IK: q = 0 clamped into the limits (URDF zero poses of legged
  // robots are the legs straight, the natural reference).
  std::vector<double> pref(na, 0.0);
  for (size_t a = 0; a < na; ++a) {
    const JointSpec& j = r.joints[r.actuated[a]];
    if (j.kind == JointKind::Revolute) pref[a] = clampToRange(0.0, j.lower, j.upper);
  }
  r.stand_pose = pref;

  // Candidate legs: chains from the body through >= 2 driven joints to an end link.
  std::vector<Candidate> legs;
  for (size_t j = 0; j < r.joints.size(); ++j) {
    const JointSpec& js = r.joints[j];
    if (!js.actuated() || !body[js.parent_link]) continue;
    Candidate c = chainFrom(r, static_cast<int>(j), p0);
    const std::string chain =
        "chain from joint '" + js.name + "' to link '" + r.links[c.foot].name + "'";
    if (c.joints.size() < 2) {
      out.notes.push_back(chain + ": not a leg (one driven joint)");
      continue;
    }
    if (c.joints.size() > static_cast<size_t>(kMaxLegDof)) {
      out.notes.push_back(chain + ": not a leg (more than " + std::to_string(kMaxLegDof) +
                          " driven joints)");
      continue;
    }
    if (!hasSphere(r.links[c.foot])) {
      throw std::invalid_argument(chain +
                                  ": its end link has no <sphere> collision to stand on; "
                                  "add a foot link with a sphere collision on a fixed "
                                  "joint at the tip of the leg");
    }
    legs.push_back(c);
  }

  // Ground reach: the lowest the foot gets over a seeded sample of the joint ranges must be
  // below the body, else the chain is an arm, a tail or a head.
  {
    RobotDescription probe = r;
    for (size_t i = 0; i < legs.size(); ++i) {
      probe.legs.push_back({"c" + std::to_string(i), legs[i].joints, legs[i].foot});
    }
    const RobotKinematics kin(probe);
    std::vector<Candidate> kept;
    uint64_t state = 0x9e3779b97f4a7c15ull;
    auto uniform = [&state]() {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    for (size_t i = 0; i < legs.size(); ++i) {
      const LegChain& ch = kin.leg(static_cast<int>(i));
      double lowest = 1e9;
      Eigen::VectorXd q(ch.dof());
      for (int s = 0; s < 2000; ++s) {
        for (int k = 0; k < ch.dof(); ++k) {
          const double lo = std::isfinite(ch.lower()(k)) ? ch.lower()(k) : -M_PI;
          const double hi = std::isfinite(ch.upper()(k)) ? ch.upper()(k) : M_PI;
          q(k) = lo + (hi - lo) * uniform();
        }
        lowest = std::min(lowest, ch.footPosition(q).z() - ch.footRadius());
      }
      if (lowest < bodyBottom - 0.02) {
        kept.push_back(legs[i]);
      } else {
        out.notes.push_back("chain to link '" + r.links[legs[i].foot].name +
                            "': not a leg (cannot reach below the body)");
      }
    }
    legs = kept;
  }
  if (legs.size() < 4) {
    throw std::invalid_argument("found " + std::to_string(legs.size()) +
                                " legs (chains from the body through two or more driven joints "
                                "to a foot with a sphere collision that reaches the ground); "
                                "EBBA's gaits need at least 4");
  }

  // Order: front to rear by hip x (rows), left before right within a row.
  double xmin = 1e9, xmax = -1e9;
  for (const auto& c : legs) {
    xmin = std::min(xmin, c.hip.x());
    xmax = std::max(xmax, c.hip.x());
  }
  const double rowTol = std::max(0.01, 0.15 * (xmax - xmin));
  std::sort(legs.begin(), legs.end(), [&](const Candidate& a, const Candidate& b) {
    if (std::fabs(a.hip.x() - b.hip.x()) > rowTol) return a.hip.x() > b.hip.x();
    return a.hip.y() > b.hip.y();
  });
  std::vector<int> row(legs.size(), 0);
  for (size_t i = 1; i < legs.size(); ++i) {
    row[i] = row[i - 1] + (std::fabs(legs[i].hip.x() - legs[i - 1].hip.x()) > rowTol ? 1 : 0);
  }
  const int rows = row.back() + 1;
  std::vector<std::string> rowNames;
  if (rows == 2) rowNames = {"f", "r"};
  if (rows == 3) rowNames = {"f", "m", "r"};
  for (int i = static_cast<int>(rowNames.size()); i < rows; ++i) {
    rowNames.push_back("row" + std::to_string(i));
  }
  if (rows != static_cast<int>(rowNames.size()) || rows == 1) rowNames.assign(rows, "");
  std::map<std::string, int> used;
  Stance st;
  for (size_t i = 0; i < legs.size(); ++i) {
    const double y = legs[i].hip.y();
    const std::string side = y > 1e-3 ? "l" : (y < -1e-3 ? "r" : "c");
    std::string name =
        (rowNames[row[i]].empty() ? "leg" + std::to_string(i) + "_" : rowNames[row[i]]) + side;
    if (used[name]++) name += std::to_string(used[name]);
    r.legs.push_back({name, legs[i].joints, legs[i].foot});
    st.sx.push_back(rows == 1 ? 0 : (row[i] == 0 ? 1 : (row[i] == rows - 1 ? -1 : 0)));
    st.sy.push_back(side == "l" ? 1 : (side == "r" ? -1 : 0));
  }

  // Stand pose: every foot point straight below where the zero-pose leg points (at most half
  // the leg's length out from the hip), all at one height, by IK.
  const size_t n = legs.size();
  RobotKinematics kin0(r);
  std::vector<double> len(n), radius(n), depthMax(n);
  std::vector<Eigen::Vector2d> xy(n);
  IkOptions ik;
  ik.tolerance = 1e-6;
  for (size_t i = 0; i < n; ++i) {
    const LegChain& ch = kin0.leg(static_cast<int>(i));
    len[i] = legLength(r, legs[i]);
    radius[i] = ch.footRadius();
    // The URDF zero pose (ignoring the limits) says where the leg points.
    const Eigen::Vector3d f0 = ch.footPosition(Eigen::VectorXd::Zero(ch.dof()));
    Eigen::Vector2d d(f0.x() - legs[i].hip.x(), f0.y() - legs[i].hip.y());
    const double reach = std::min(d.norm(), 0.5 * len[i]);
    xy[i] = legs[i].hip.head<2>() +
            (d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized() * reach) : Eigen::Vector2d::Zero());
    // Deepest reachable point below xy: scan from the full length up, then refine.
    auto reaches = [&](double depth) {
      const Eigen::Vector3d t(xy[i].x(), xy[i].y(), legs[i].hip.z() - depth);
      IkOptions o = ik;
      o.restarts = 8;
      return ch.inverse(t, ch.standPose(), o).converged;
    };
    double deep = 0.0, shallowFail = len[i];
    for (int s = 40; s >= 1; --s) {
      const double d2 = len[i] * s / 40.0;
      if (reaches(d2)) {
        deep = d2;
        break;
      }
      shallowFail = d2;
    }
    if (deep <= 0.0) {
      throw std::invalid_argument("leg '" + r.legs[i].name +
                                  "': no foot point below its hip is reachable");
    }
    double hi = std::max(shallowFail, deep);
    for (int it = 0; it < 20 && hi > deep; ++it) {
      const double mid = 0.5 * (deep + hi);
      (reaches(mid) ? deep : hi) = mid;
    }
    depthMax[i] = deep;
  }
  double H = options.stand_height;
  std::string heightWhy = "given with --stand-height";
  if (H <= 0.0) {
    H = 1e9;
    for (size_t i = 0; i < n; ++i) {
      H = std::min(H, -(legs[i].hip.z() - options.stand_depth_share * depthMax[i]) + radius[i]);
    }
    heightWhy = fmt(100 * options.stand_depth_share, 3) +
                " % of the shallowest leg's deepest reach below its hip, plus the foot radius";
  }
  if (H + bodyBottom <= 0.0) {
    throw std::invalid_argument("stand height " + fmt(H) + " m puts the body (lowest point " +
                                fmt(-bodyBottom) + " m below its origin) on the ground");
  }
  r.stand_height = H;

  // Per leg: IK from seeds spread over the joint ranges; the solution nearest the preferred
  // posture wins, ties broken toward knees pointing inward (front knees back, rear knees
  // forward, as on Charlie and ANYmal), which keeps the legs out of each other's way.
  r.stand_pose = pref;
  for (size_t i = 0; i < n; ++i) {
    const LegChain& ch = kin0.leg(static_cast<int>(i));
    const Eigen::Vector3d t(xy[i].x(), xy[i].y(), -H + radius[i]);
    const int dof = ch.dof();
    Eigen::VectorXd p(dof), range(dof), lo(dof), hi(dof);
    for (int k = 0; k < dof; ++k) {
      p(k) = pref[ch.actuatedIndices()[k]];
      lo(k) = std::isfinite(ch.lower()(k)) ? std::max(ch.lower()(k), -M_PI) : -M_PI;
      hi(k) = std::isfinite(ch.upper()(k)) ? std::min(ch.upper()(k), M_PI) : M_PI;
      range(k) = std::max(hi(k) - lo(k), 1e-3);
    }
    double best = std::numeric_limits<double>::infinity();
    Eigen::VectorXd bestQ;
    int seeds = 1;
    for (int k = 0; k < dof; ++k) seeds *= 3;
    for (int s = -1; s < seeds; ++s) {
      Eigen::VectorXd seed = p;
      for (int k = 0, code = s; s >= 0 && k < dof; ++k, code /= 3) {
        seed(k) = lo(k) + range(k) * (0.2 + 0.3 * (code % 3));
      }
      const IkResult res = ch.inverse(t, seed, ik);
      if (!res.converged) continue;
      double cost = ((res.q - p).array() / range.array()).square().sum();
      if (st.sx[i] != 0 && dof >= 2) {
        // The leg's inner joints (all but the first) relative to the foot, signed inward.
        std::vector<double> q = pref;
        for (int k = 0; k < dof; ++k) q[ch.actuatedIndices()[k]] = res.q(k);
        const std::vector<Eigen::Isometry3d> poses = r.linkPoses(q);
        double inward = 0.0;
        for (int k = 1; k < dof; ++k) {
          const JointSpec& js = r.joints[ch.jointIndices()[k]];
          const double x = (poses[js.parent_link] * js.origin).translation().x();
          inward += -st.sx[i] * (x - t.x()) / std::max(len[i], 1e-3) / (dof - 1);
        }
        cost -= 0.05 * inward;
      }
      if (cost < best - 1e-9) {
        best = cost;
        bestQ = res.q;
      }
    }
    if (bestQ.size() == 0) {
      throw std::invalid_argument("leg '" + r.legs[i].name + "': no stand pose with the foot at " +
                                  fmt(H) + " m below the body");
    }
    for (int k = 0; k < dof; ++k) r.stand_pose[ch.actuatedIndices()[k]] = bestQ(k);
  }

  const RobotKinematics kin(r);
  st.feet = kin.footPositions(r.stand_pose);
  st.height = H;
  auto rowMean = [&](int rr, bool x) {
    double s = 0.0;
    int c = 0;
    for (size_t i = 0; i < n; ++i) {
      if (row[i] == rr) {
        s += x ? st.feet[i].x() : st.feet[i].y();
        ++c;
      }
    }
    return c ? s / c : 0.0;
  };
  st.base_x = rows > 1 ? rowMean(0, true) - rowMean(rows - 1, true) : 0.0;
  {
    double l = 0, rr = 0;
    int nl = 0, nr = 0;
    for (size_t i = 0; i < n; ++i) {
      if (st.sy[i] > 0) {
        l += st.feet[i].y();
        ++nl;
      } else if (st.sy[i] < 0) {
        rr += st.feet[i].y();
        ++nr;
      }
    }
    st.base_y = (nl && nr) ? l / nl - rr / nr : 0.0;
  }
  double legLen = 0.0, minOmega = 1e9;
  std::vector<std::array<double, 2>> driveLimits;  // [effort, velocity] per drive class
  for (size_t i = 0; i < n; ++i) legLen += len[i] / n;
  for (int a : r.actuated) {
    minOmega = std::min(minOmega, r.joints[a].velocity);
  }
  double minRowGap = 1e9;
  for (int rr = 0; rr + 1 < rows; ++rr) {
    minRowGap = std::min(minRowGap, rowMean(rr, true) - rowMean(rr + 1, true));
  }

  // Behavior limits (Appendix order). Each extreme is checked by IK of all legs with the other
  // parameters at their defaults and kept at 80 % of the reachable extreme, so that
  // combinations keep a margin.
  auto& B = out.behavior;
  auto& W = out.behavior_why;
  auto set = [&](Param p, double mn, double mx, double def, const std::string& why) {
    B[static_cast<int>(p)] = {mn, mx, clampToRange(def, mn, mx)};
    W[static_cast<int>(p)] = why;
  };
  const double margin = 0.8;
  const std::string reach = "80 % of the IK-reachable extreme";

  // Step height first: the stroke search lifts the feet by it.
  const double liftMax = largestReachable(kin, st, 0.6 * (H), [](double a) {
    Pose p;
    p.lift = a;
    return std::vector<Pose>{p};
  });
  const double liftDef = std::min(0.25 * (H), 0.5 * liftMax);
  set(Param::step_length_z, 0.3 * liftDef, std::max(liftDef, margin * liftMax), liftDef,
      "25 % of the stand height (at most half the reachable lift); max " + reach);

  const double strideCap = std::min(0.7 * legLen, rows > 1 ? 0.9 * minRowGap : 0.7 * legLen);
  const double halfX = largestReachable(kin, st, 0.5 * strideCap, [&](double a) {
    std::vector<Pose> v;
    for (double s : {-a, a}) {
      for (double lift : {0.0, liftDef}) {
        Pose p;
        p.step_x = s;
        p.lift = lift;
        v.push_back(p);
      }
    }
    return v;
  });
  const double stepX = margin * 2.0 * halfX;
  set(Param::step_length_x, -stepX, stepX, 0.0,
      "+-" + reach + " of the foot at half a step, on the ground and lifted (capped at 0.9 x " +
          "the row spacing so neighbouring feet never meet)");
  const double halfY = largestReachable(kin, st, 0.25 * strideCap, [&](double a) {
    std::vector<Pose> v;
    for (double s : {-a, a}) {
      for (double lift : {0.0, liftDef}) {
        Pose p;
        p.step_y = s;
        p.lift = lift;
        v.push_back(p);
      }
    }
    return v;
  });
  const double stepY = margin * 2.0 * halfY;
  set(Param::step_length_y, -stepY, stepY, 0.0, "+-" + reach + " sideways, as step_length_x");
  const double halfTurn = largestReachable(kin, st, 0.25, [&](double a) {
    std::vector<Pose> v;
    for (double s : {-a, a}) {
      Pose p;
      p.turn = s;
      v.push_back(p);
    }
    return v;
  });
  set(Param::turn_rate, -margin * 2 * halfTurn, margin * 2 * halfTurn, 0.0,
      "+-" + reach + " of a turn about the body centre (rad per cycle)");

  auto symmetric = [&](Param param, double cap, const std::function<void(Pose&, double)>& apply,
                       const std::string& why) {
    const double a = largestReachable(kin, st, cap, [&](double v) {
      std::vector<Pose> out;
      for (double s : {-v, v}) {
        Pose p;
        apply(p, s);
        out.push_back(p);
      }
      return out;
    });
    set(param, -margin * a, margin * a, 0.0, why);
  };
  symmetric(
      Param::body_rot_roll, 0.2, [](Pose& p, double v) { p.roll = v; },
      "+-" + reach + ", at most 0.2 rad");
  symmetric(
      Param::body_rot_pitch, 0.2, [](Pose& p, double v) { p.pitch = v; },
      "+-" + reach + ", at most 0.2 rad");
  symmetric(
      Param::body_rot_yaw, 0.2, [](Pose& p, double v) { p.yaw = v; },
      "+-" + reach + ", at most 0.2 rad");
  symmetric(
      Param::body_shift_x, 0.125 * std::max(st.base_x, 0.05),
      [](Pose& p, double v) { p.shift_x = v; },
      "+-" + reach + ", at most a quarter of the half stance length");
  symmetric(
      Param::body_shift_y, 0.125 * std::max(st.base_y, 0.05),
      [](Pose& p, double v) { p.shift_y = v; },
      "+-" + reach + ", at most a quarter of the half stance width");

  // Body height: up to 20 % either way, reachable, the body clear of the ground by half its
  // stand clearance.
  const double up = largestReachable(kin, st, 0.2 * H, [&](double a) {
    Pose p;
    p.height = H + a;
    return std::vector<Pose>{p};
  });
  const double clearance = H + bodyBottom;
  const double down = std::min(largestReachable(kin, st, 0.2 * H,
                                                [&](double a) {
                                                  Pose p;
                                                  p.height = H - a;
                                                  return std::vector<Pose>{p};
                                                }),
                               0.5 * clearance);
  set(Param::body_shift_z, H - margin * down, H + margin * up, H,
      "the stand height; " + reach + " up and down (down at most half the body's clearance)");

  // Stance size: up to 20 % either way, reachable.
  if (st.base_x > 0) {
    const double dx = largestReachable(kin, st, 0.2 * st.base_x, [&](double a) {
      Pose p1, p2;
      p1.base_x = st.base_x + a;
      p2.base_x = st.base_x - a;
      return std::vector<Pose>{p1, p2};
    });
    set(Param::step_base_x, st.base_x - margin * dx, st.base_x + margin * dx, st.base_x,
        "front-to-rear foot distance of the stand pose; " + reach + " (at most 20 %)");
  } else {
    set(Param::step_base_x, 0.0, 0.0, 0.0, "one row of legs: no front-to-rear distance");
  }
  if (st.base_y > 0) {
    const double dy = largestReachable(kin, st, 0.2 * st.base_y, [&](double a) {
      Pose p1, p2;
      p1.base_y = st.base_y + a;
      p2.base_y = st.base_y - a;
      return std::vector<Pose>{p1, p2};
    });
    set(Param::step_base_y, st.base_y - margin * dy, st.base_y + margin * dy, st.base_y,
        "left-to-right foot distance of the stand pose; " + reach + " (at most 20 %)");
  } else {
    set(Param::step_base_y, 0.0, 0.0, 0.0, "no left/right pairs: no lateral distance");
  }

  // Gait timing. Six legs: the tripod (phase_shift 0); otherwise the single-leg wave gait
  // (phase_shift 1), statically stable with four legs. The swing takes 75 % of the longest
  // swing eq. 3.8 allows (lift 15 %, shift 45 %, down 15 %).
  const bool tripod = n == 6;
  const double phase = tripod ? 0.0 : 1.0;
  const double maxSwing = maxSwingTime(phase, static_cast<int>(n));
  set(Param::phase_shift, 0.0, 1.0, phase,
      tripod ? "tripod gait for six legs" : "one leg after the other (statically stable)");
  set(Param::phase_shortage, 0.0, 0.9, 0.0, "no shortage by default");
  set(Param::com_cpg_scale, 0.0, 1.0, tripod ? 0.0 : 0.5,
      tripod ? "a tripod always stands on a triangle: no COM shift"
             : "half the shift toward the coming support triangle (thesis 3.3.3)");
  set(Param::t_lift, 0.02, std::min(0.3, maxSwing), 0.15 * maxSwing,
      "15 % of the longest swing of eq. 3.8 (" + fmt(maxSwing, 3) + " of the cycle)");
  set(Param::t_down, 0.02, std::min(0.3, maxSwing), 0.15 * maxSwing, "as t_lift");
  set(Param::t_shift, 0.05, 0.8, 0.45 * maxSwing, "45 % of the longest swing of eq. 3.8");
  // Cycle time: the reference robots' (hexapod tripod 2 s at 0.53 m legs, quadruped walk 4 s at
  // 0.44 m) scaled by the square root of the leg length (equal Froude number); the shortest
  // cycle still carries a full step through the shift phase at 60 % of the slowest joint's
  // speed at the leg's length.
  const double tRef = tripod ? 2.0 * std::sqrt(legLen / 0.53) : 4.0 * std::sqrt(legLen / 0.44);
  const double tShift = 0.45 * maxSwing;
  const double tMin = std::max(0.5 * tRef, stepX / (tShift * 0.6 * minOmega * legLen));
  set(Param::t_cycle, tMin, std::max(2.0 * tRef, tMin), std::max(tRef, tMin),
      "the reference gait's cycle scaled by sqrt(leg length " + fmt(legLen, 3) +
          " m); min: a full step in the shift phase at 60 % of the slowest joint's speed");

  // Drives and power (thesis 3.4, eq. 3.14, the drive model of resources/robots/README.md).
  // Without data sheets every distinct pair of URDF effort and velocity limits is one drive
  // class sized as the reference robots' drives (a frameless BLDC motor on a 100:1 harmonic
  // drive): the URDF effort is the drive's peak, motor peak x N x 0.75 at 10 A motor current;
  // the copper losses at that peak, through the walking efficiency eta = 0.5, are 15 W per N m
  // of peak torque (the reference drives: 10 - 32 W/(N m)); the no-load torque is 4 % of the
  // motor's peak (reference 3 - 5 %); 2 W joint electronics; central electronics 1.5 W per kg of
  // robot (the reference robots' 40 W / 23 kg and 45 W / 28 kg).
  const double mass = r.totalMass();
  r.power = PowerSpec{};
  r.power.electronics_w = 1.5 * mass;
  r.power.drive_of_joint.assign(r.actuated.size(), -1);
  for (size_t a = 0; a < r.actuated.size(); ++a) {
    const JointSpec& j = r.joints[r.actuated[a]];
    int cls = -1;
    for (size_t c = 0; c < driveLimits.size(); ++c) {
      if (driveLimits[c][0] == j.effort && driveLimits[c][1] == j.velocity)
        cls = static_cast<int>(c);
    }
    if (cls < 0) {
      cls = static_cast<int>(r.power.drives.size());
      driveLimits.push_back({j.effort, j.velocity});
      DriveSpec d;
      d.name = "drive_" + std::to_string(cls + 1);
      d.gear_ratio = 100.0;
      d.gear_efficiency = 0.5;
      d.electronics_w = 2.0;
      const double motorPeak = j.effort / (d.gear_ratio * 0.75);
      d.torque_constant_nm_per_a = motorPeak / 10.0;
      const double copperPerNm2 = 15.0 / j.effort;  // W/(N m)^2: 15 W per N m at the peak
      d.resistance_ohm = copperPerNm2 * d.outputTorquePerAmp() * d.outputTorquePerAmp();
      d.no_load_torque_nm = 0.04 * motorPeak;
      r.power.drives.push_back(d);
    }
    r.power.drive_of_joint[a] = cls;
  }
  out.derived.push_back({"power.electronics_w", "1.5 W per kg of robot (" + fmt(mass, 4) +
                                                    " kg), as the reference robots"});
  out.derived.push_back(
      {"power.drives",
       "one class per distinct URDF effort and velocity limit, sized as the reference drives: "
       "the effort is the peak (motor peak x N x 0.75 at 10 A), copper losses at the peak 15 W "
       "per N m, no-load torque 4 % of the motor's peak, 2 W electronics per joint"});
  // Scoring limits (thesis 5.3.1), scaled by mass from the reference hexapod's (23 kg: 0.7 - 1.4
  // Wh/m, 150 - 300 W): 0.03 - 0.06 Wh/m and 6.5 - 13 W per kg.
  r.scoring.efficiency_wh_per_m = std::array<double, 2>{0.03 * mass, 0.06 * mass};
  r.scoring.power_w = std::array<double, 2>{6.5 * mass, 13.0 * mass};
  out.derived.push_back({"scoring",
                         "the reference hexapod's limits (23 kg: 0.7 - 1.4 Wh/m, 150 - 300 W) "
                         "scaled by the mass, " +
                             fmt(mass, 4) + " kg"});
  out.derived.push_back({"stand_height", heightWhy});

  // Static torques in the stand pose (weight shared by the feet): a note if a joint needs more
  // than half its effort limit.
  const double fz = mass * kG / n;
  for (size_t i = 0; i < n; ++i) {
    const LegChain& ch = kin.leg(static_cast<int>(i));
    const Eigen::VectorXd q = kin.legJoints(static_cast<int>(i), r.stand_pose);
    const Eigen::VectorXd tau = ch.jacobian(q).transpose() * Eigen::Vector3d(0, 0, -fz);
    for (int k = 0; k < ch.dof(); ++k) {
      const JointSpec& j = r.joints[ch.jointIndices()[k]];
      if (std::fabs(tau(k)) > 0.5 * j.effort) {
        out.notes.push_back("joint '" + j.name + "' holds " + fmt(std::fabs(tau(k)), 3) +
                            " N m standing, over half its effort limit " + fmt(j.effort, 3));
      }
    }
  }
  return out;
}

namespace {
// A name as a YAML scalar: plain when it is a plain word, else double-quoted (URDF names may
// hold spaces, colons or quotes).
std::string yamlScalar(const std::string& v) {
  const bool plain = !v.empty() &&
                     std::all_of(v.begin(), v.end(),
                                 [](char c) {
                                   return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
                                          c == '-' || c == '.' || c == '/';
                                 }) &&
                     !std::isdigit(static_cast<unsigned char>(v[0])) && v[0] != '-' && v[0] != '.';
  std::string lower = v;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool keyword = lower == "true" || lower == "false" || lower == "yes" || lower == "no" ||
                       lower == "on" || lower == "off" || lower == "null";
  if (plain && !keyword) return v;
  std::string q = "\"";
  for (char c : v) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}
}  // namespace

std::string robotYaml(const RobotSetup& s, const std::string& urdf_ref) {
  const RobotDescription& r = s.robot;
  std::ostringstream y;
  y << "# Written by `ebba robot init` from " << urdf_ref
    << ". Every value is derived from the URDF;\n"
    << "# the comments say how. Edit freely: `ebba robot check --robot DIR` checks the result.\n";
  for (const auto& note : s.notes) y << "# note: " << note << "\n";
  y << "name: " << yamlScalar(r.name) << "\n";
  y << "description: "
    << yamlScalar(r.name + ": " + std::to_string(r.legs.size()) + " legs, " +
                  std::to_string(r.actuated.size()) + " driven joints, " + fmt(r.totalMass(), 4) +
                  " kg (from " + urdf_ref + ")")
    << "\n";
  y << "urdf: " << yamlScalar(urdf_ref) << "\n";
  y << "base_link: " << yamlScalar(r.links[0].name) << "          # the URDF's root link\n";
  y << "legs:                      # chains from the body to a foot that reaches the ground;\n"
    << "                           # order = leg index: front to rear, left before right\n";
  for (const auto& leg : r.legs) {
    y << "  - name: " << leg.name << "\n    joints: [";
    for (size_t k = 0; k < leg.joints.size(); ++k) {
      y << (k ? ", " : "") << yamlScalar(r.joints[leg.joints[k]].name);
    }
    y << "]\n    foot_link: " << yamlScalar(r.links[leg.foot_link].name)
      << "        # the chain's end link with a sphere collision\n";
  }
  y << "stand_pose:                # IK of every leg: feet at z = -stand_height + foot radius,\n"
    << "                           # nearest the URDF zero pose, knees pointing inward\n";
  for (size_t a = 0; a < r.actuated.size(); ++a) {
    y << "  " << yamlScalar(r.joints[r.actuated[a]].name) << ": " << std::setprecision(6)
      << std::fixed << r.stand_pose[a] << std::defaultfloat << "\n";
  }
  auto why = [&](const std::string& key) {
    for (const auto& d : s.derived) {
      if (d.key == key) return d.why;
    }
    return std::string();
  };
  y << "stand_height: " << fmt(r.stand_height, 5) << "        # m: " << why("stand_height") << "\n";
  y << "servo:\n  position_gain: 40.0      # 1/s, the reference drives' position loop\n";
  y << "power:                     # thesis 3.4, eq. 3.14 (resources/robots/README.md)\n"
    << "  electronics_w: " << fmt(r.power.electronics_w, 4)
    << "        # W: " << why("power.electronics_w") << "\n"
    << "  drives:                   # " << why("power.drives") << "\n";
  for (size_t c = 0; c < r.power.drives.size(); ++c) {
    const DriveSpec& d = r.power.drives[c];
    y << "    " << d.name << ":\n      joints: [";
    bool first = true;
    for (size_t a = 0; a < r.actuated.size(); ++a) {
      if (r.power.drive_of_joint[a] != static_cast<int>(c)) continue;
      y << (first ? "" : ", ") << yamlScalar(r.joints[r.actuated[a]].name);
      first = false;
    }
    y << "]\n      electronics_w: " << fmt(d.electronics_w, 4)
      << "\n      torque_constant_nm_per_a: " << fmt(d.torque_constant_nm_per_a, 6)
      << "\n      resistance_ohm: " << fmt(d.resistance_ohm, 6)
      << "\n      gear_ratio: " << fmt(d.gear_ratio, 4)
      << "\n      gear_efficiency: " << fmt(d.gear_efficiency, 4)
      << "\n      no_load_torque_nm: " << fmt(d.no_load_torque_nm, 6) << "\n";
  }
  if (r.scoring.efficiency_wh_per_m && r.scoring.power_w) {
    const auto& e = *r.scoring.efficiency_wh_per_m;
    const auto& p = *r.scoring.power_w;
    y << "scoring:                   # thesis 5.3.1: [value scoring 100 %, value scoring 0 %]; "
      << why("scoring") << "\n  efficiency_wh_per_m: [" << fmt(e[0], 4) << ", " << fmt(e[1], 4)
      << "]\n  power_w: [" << fmt(p[0], 4) << ", " << fmt(p[1], 4) << "]\n";
  }
  y << "sensors:                   # noise of the reference robots' sensors (0 = exact)\n"
    << "  joint_position_rad: 0.0005\n  joint_velocity_rad_s: 0.005\n  joint_torque_nm: 0.05\n"
    << "  foot_force_n: 0.5\n  imu_orientation_deg: 0.2\n  imu_gyro_rad_s: 0.002\n"
    << "  imu_accel_m_s2: 0.02\n";
  y << "contact:                   # rubber feet on ground, the body slides; normal softness as a\n"
    << "                           # spring-damper (N/m, N s/m), the reference robots'\n"
    << "  foot: {mu: 1.0, stiffness: 20000000.0, damping: 80000.0}\n"
    << "  body: {mu: 0.5, stiffness: 20000000.0, damping: 80000.0}\n";
  y << "tip_over:                  # a fall: body roll or pitch beyond these\n"
    << "  max_roll_deg: " << fmt(s.max_tilt_deg) << "\n  max_pitch_deg: " << fmt(s.max_tilt_deg)
    << "\n";
  y << "behavior:                  # thesis Appendix, 19 parameters: [min, max, default]\n";
  for (int i = 0; i < kBehaviorSize; ++i) {
    const ParamLimits& l = s.behavior[i];
    y << "  " << paramInfo()[i].name << ": [" << fmt(l.min) << ", " << fmt(l.max) << ", "
      << fmt(l.def) << "]  # " << s.behavior_why[i] << "\n";
  }
  return y.str();
}

std::vector<ReachCheck> checkReachability(const RobotDescription& robot,
                                          const BehaviorSchema& schema) {
  const RobotKinematics kin(robot);
  const Behavior d = schema.defaults();
  Stance st;
  st.feet = kin.footPositions(robot.stand_pose);
  st.height = robot.stand_height;
  st.base_x = d[Param::step_base_x];
  st.base_y = d[Param::step_base_y];
  // The controller's basic-stance signs (PostureController): by the leg's place around the
  // centre of the stand feet.
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& f : st.feet) c += f.head<2>() / st.feet.size();
  for (const auto& f : st.feet) {
    st.sx.push_back(f.x() > c.x() + 0.01 ? 1 : (f.x() < c.x() - 0.01 ? -1 : 0));
    st.sy.push_back(f.y() > c.y() + 0.01 ? 1 : (f.y() < c.y() - 0.01 ? -1 : 0));
  }
  std::vector<ReachCheck> out;
  auto check = [&](const std::string& what, const std::vector<Pose>& poses) {
    ReachCheck rc;
    rc.what = what;
    for (const Pose& p : poses) {
      int leg = -1;
      const double e = worstMiss(kin, targets(st, p), &leg);
      if (e > rc.worst_error_m) {
        rc.worst_error_m = e;
        rc.worst_leg = leg >= 0 ? robot.legs[leg].name : "";
      }
    }
    rc.ok = rc.worst_error_m == 0.0;
    out.push_back(rc);
  };
  // Stand pose itself: the feet at the stand height, level.
  {
    ReachCheck rc;
    rc.what = "stand pose: every foot at the stand height";
    const std::vector<Eigen::Isometry3d> poses = robot.linkPoses(robot.stand_pose);
    for (size_t i = 0; i < st.feet.size(); ++i) {
      // The lowest point of the foot's sphere (its centre may sit off the link origin).
      const int foot = robot.legs[i].foot_link;
      double bottom = st.feet[i].z() - kin.leg(i).footRadius();
      for (const auto& c : robot.links[foot].collisions) {
        if (c.kind == CollisionKind::Sphere) {
          bottom = (poses[foot] * c.origin).translation().z() - c.size.x();
          break;
        }
      }
      const double e = std::fabs(bottom + robot.stand_height);
      if (e > rc.worst_error_m) {
        rc.worst_error_m = e;
        rc.worst_leg = robot.legs[i].name;
      }
    }
    rc.ok = rc.worst_error_m < 2e-3;
    out.push_back(rc);
  }
  const auto& L = [&](Param p) { return schema.limits(p); };
  auto pair = [&](auto apply) {
    std::vector<Pose> v;
    for (int s : {-1, 1}) {
      Pose p;
      apply(p, s);
      v.push_back(p);
    }
    return v;
  };
  const double lift = d[Param::step_length_z];
  check("step_length_x limits, feet on the ground and lifted", [&] {
    std::vector<Pose> v;
    for (double s : {L(Param::step_length_x).min, L(Param::step_length_x).max}) {
      for (double z : {0.0, lift}) {
        Pose p;
        p.step_x = 0.5 * s;
        p.lift = z;
        v.push_back(p);
      }
    }
    return v;
  }());
  check("step_length_y limits", [&] {
    std::vector<Pose> v;
    for (double s : {L(Param::step_length_y).min, L(Param::step_length_y).max}) {
      Pose p;
      p.step_y = 0.5 * s;
      v.push_back(p);
    }
    return v;
  }());
  check("step_length_z max", [&] {
    Pose p;
    p.lift = L(Param::step_length_z).max;
    return std::vector<Pose>{p};
  }());
  check("turn_rate limits", pair([&](Pose& p, int s) {
          p.turn = 0.5 * (s < 0 ? L(Param::turn_rate).min : L(Param::turn_rate).max);
        }));
  check("body_shift_z limits", pair([&](Pose& p, int s) {
          p.height = s < 0 ? L(Param::body_shift_z).min : L(Param::body_shift_z).max;
        }));
  check("step_base_x/y limits", [&] {
    std::vector<Pose> v;
    for (int s : {-1, 1}) {
      Pose p;
      p.base_x = s < 0 ? L(Param::step_base_x).min : L(Param::step_base_x).max;
      p.base_y = s < 0 ? L(Param::step_base_y).min : L(Param::step_base_y).max;
      v.push_back(p);
    }
    return v;
  }());
  check("body rotation limits", [&] {
    std::vector<Pose> v;
    for (int s : {-1, 1}) {
      Pose a, b, c2;
      a.roll = s < 0 ? L(Param::body_rot_roll).min : L(Param::body_rot_roll).max;
      b.pitch = s < 0 ? L(Param::body_rot_pitch).min : L(Param::body_rot_pitch).max;
      c2.yaw = s < 0 ? L(Param::body_rot_yaw).min : L(Param::body_rot_yaw).max;
      v.insert(v.end(), {a, b, c2});
    }
    return v;
  }());
  return out;
}

}  // namespace ebba::control
