#include "core/robot_description.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "core/input_error.h"
#include "core/resources.h"
#include "core/urdf_loader.h"

namespace fs = std::filesystem;

namespace ebba {

int RobotDescription::findLink(const std::string& n) const {
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

int RobotDescription::findJoint(const std::string& n) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

int RobotDescription::actuatedIndex(int joint) const {
  for (size_t i = 0; i < actuated.size(); ++i) {
    if (actuated[i] == joint) return static_cast<int>(i);
  }
  return -1;
}

double RobotDescription::totalMass() const {
  double m = 0.0;
  for (const auto& l : links) m += l.mass;
  return m;
}

std::vector<Eigen::Isometry3d> RobotDescription::linkPoses(const std::vector<double>& q) const {
  std::vector<Eigen::Isometry3d> poses(links.size(), Eigen::Isometry3d::Identity());
  std::vector<double> angle(joints.size(), 0.0);
  for (size_t i = 0; i < actuated.size() && i < q.size(); ++i) angle[actuated[i]] = q[i];
  // Links are stored parents first (see loadRobotDescription), so one pass suffices.
  for (size_t l = 0; l < links.size(); ++l) {
    const int j = links[l].parent_joint;
    if (j < 0) continue;
    const JointSpec& js = joints[j];
    Eigen::Isometry3d t = poses[js.parent_link] * js.origin;
    if (js.actuated()) t.rotate(Eigen::AngleAxisd(angle[j], js.axis));
    poses[l] = t;
  }
  return poses;
}

namespace {

ContactSpec readContact(const YamlNode& n) {
  // ERP and CFM are per-step quantities: a file giving them would change its meaning with the
  // physics step, so it is told what to give instead.
  for (const char* old : {"soft_erp", "soft_cfm"}) {
    if (n.has(old)) {
      n[old].fail("is a per-step value; give stiffness (N/m) and damping (N s/m) instead");
    }
  }
  n.requireKnownKeys({"mu", "stiffness", "damping"});
  ContactSpec c;
  c.mu = n.get("mu", c.mu);
  c.stiffness = n.get("stiffness", c.stiffness);
  c.damping = n.get("damping", c.damping);
  if (c.mu < 0.0) n["mu"].fail("friction must be >= 0");
  if (!(c.stiffness > 0.0)) n["stiffness"].fail("must be > 0 (N/m)");
  if (!(c.damping >= 0.0)) n["damping"].fail("must be >= 0 (N s/m)");
  return c;
}

double nonNegative(const YamlNode& parent, const std::string& key, double def) {
  if (!parent.has(key)) return def;
  const double v = parent[key].asDouble();
  if (v < 0.0) parent[key].fail("must be >= 0");
  return v;
}

double positive(const YamlNode& parent, const std::string& key) {
  const double v = parent[key].asDouble();
  if (!(v > 0.0)) parent[key].fail("must be > 0");
  return v;
}

// [value scoring 100 %, value scoring 0 %] of thesis 5.3.1.
std::array<double, 2> scoreLimits(const YamlNode& n) {
  const auto a = n.asArray<2>();
  if (a[0] == a[1]) n.fail("the two limits must differ (the values scoring 100 % and 0 %)");
  if (a[0] < 0.0 || a[1] < 0.0) n.fail("limits must not be negative");
  return a;
}

// The power model of eq. 3.14: the central electronics and one drive class per driven joint.
void readPower(const YamlNode& p, RobotDescription& r) {
  if (p.has("copper_loss_w_per_nm2")) {
    p["copper_loss_w_per_nm2"].fail(
        "replaced by 'power.drives' (per drive class: torque_constant_nm_per_a, resistance_ohm, "
        "gear_ratio, gear_efficiency, ...; see resources/robots/README.md)");
  }
  p.requireKnownKeys({"electronics_w", "drives"});
  r.power.electronics_w = nonNegative(p, "electronics_w", 0.0);
  r.power.drive_of_joint.assign(r.actuated.size(), -1);
  if (!p.has("drives")) return;
  const YamlNode ds = p["drives"];
  if (!ds.isMap() || ds.size() == 0) ds.fail("expected a map of drive class name to its fields");
  for (const auto& name : ds.keys()) {
    const YamlNode d = ds[name];
    d.requireKnownKeys({"joints", "electronics_w", "torque_constant_nm_per_a", "resistance_ohm",
                        "gear_ratio", "gear_efficiency", "no_load_torque_nm"});
    DriveSpec drive;
    drive.name = name;
    drive.electronics_w = nonNegative(d, "electronics_w", 0.0);
    drive.torque_constant_nm_per_a = positive(d, "torque_constant_nm_per_a");
    drive.resistance_ohm = nonNegative(d, "resistance_ohm", 0.0);
    drive.gear_ratio = positive(d, "gear_ratio");
    drive.gear_efficiency = positive(d, "gear_efficiency");
    if (drive.gear_efficiency > 1.0) d["gear_efficiency"].fail("must be in (0, 1]");
    drive.no_load_torque_nm = nonNegative(d, "no_load_torque_nm", 0.0);
    const int index = static_cast<int>(r.power.drives.size());
    const YamlNode js = d["joints"];
    if (!js.isSequence() || js.size() == 0) js.fail("expected a list of driven joint names");
    for (size_t k = 0; k < js.size(); ++k) {
      const std::string jn = js.at(k).asString();
      const int ji = r.findJoint(jn);
      if (ji < 0 || !r.joints[ji].actuated()) {
        js.at(k).fail("no driven joint '" + jn + "' in " + r.urdf_file);
      }
      int& slot = r.power.drive_of_joint[r.actuatedIndex(ji)];
      if (slot >= 0) {
        const std::string other =
            slot == index ? name : r.power.drives[static_cast<size_t>(slot)].name;
        js.at(k).fail("joint '" + jn + "' already has the drive '" + other + "'");
      }
      slot = index;
    }
    r.power.drives.push_back(drive);
  }
  for (size_t i = 0; i < r.actuated.size(); ++i) {
    if (r.power.drive_of_joint[i] < 0) {
      ds.fail("driven joint '" + r.joints[r.actuated[i]].name + "' has no drive class");
    }
  }
}

}  // namespace

RobotDescription loadUrdfDescription(const std::string& urdf_file) {
  RobotDescription r;
  r.dir = fs::path(urdf_file).parent_path().string();
  loadUrdfInto(urdf_file, robotPackagePath(), r);
  r.name = r.links.empty() ? "" : fs::path(urdf_file).stem().string();
  r.base_link = 0;
  for (size_t j = 0; j < r.joints.size(); ++j) {
    if (r.joints[j].actuated()) r.actuated.push_back(static_cast<int>(j));
  }
  r.stand_pose.assign(r.actuated.size(), 0.0);
  return r;
}

RobotDescription loadRobotDescription(const std::string& dir) {
  RobotDescription r;
  r.dir = dir;
  r.yaml_file = (fs::path(dir) / "robot.yaml").string();
  const YamlNode y = YamlNode::loadFile(r.yaml_file);
  y.requireKnownKeys({"name", "description", "urdf", "base_link", "legs", "stand_pose",
                      "stand_height", "servo", "power", "scoring", "sensors", "contact", "tip_over",
                      "behavior", "features", "library"});
  r.name = y["name"].asString();
  r.description = y.get("description", "");
  loadUrdfInto((fs::path(dir) / y["urdf"].asString()).string(), robotPackagePath(), r);

  const std::string base = y["base_link"].asString();
  r.base_link = r.findLink(base);
  if (r.base_link != 0) {
    y["base_link"].fail(r.base_link < 0 ? "no link '" + base + "' in the URDF"
                                        : "'" + base + "' is not the URDF's root link");
  }
  for (size_t j = 0; j < r.joints.size(); ++j) {
    if (r.joints[j].actuated()) r.actuated.push_back(static_cast<int>(j));
  }

  const YamlNode legs = y["legs"];
  if (!legs.isSequence() || legs.size() == 0) legs.fail("expected a non-empty list of legs");
  std::set<int> used;
  for (size_t i = 0; i < legs.size(); ++i) {
    const YamlNode l = legs.at(i);
    l.requireKnownKeys({"name", "joints", "foot_link"});
    LegSpec leg;
    leg.name = l["name"].asString();
    const YamlNode js = l["joints"];
    if (!js.isSequence() || js.size() == 0) js.fail("expected a list of joint names");
    for (size_t k = 0; k < js.size(); ++k) {
      const std::string jn = js.at(k).asString();
      const int ji = r.findJoint(jn);
      if (ji < 0) js.at(k).fail("no joint '" + jn + "' in " + r.urdf_file);
      if (!r.joints[ji].actuated()) js.at(k).fail("joint '" + jn + "' is fixed");
      if (!used.insert(ji).second) js.at(k).fail("joint '" + jn + "' belongs to two legs");
      if (k > 0 && r.joints[ji].parent_link != r.joints[leg.joints.back()].child_link) {
        // Allow fixed links in between: walk up from this joint to the previous one.
        int link = r.joints[ji].parent_link;
        while (link >= 0 && link != r.joints[leg.joints.back()].child_link) {
          const int pj = r.links[link].parent_joint;
          if (pj < 0 || r.joints[pj].actuated()) {
            link = -1;
            break;
          }
          link = r.joints[pj].parent_link;
        }
        if (link < 0) js.at(k).fail("joint '" + jn + "' does not follow the previous leg joint");
      }
      leg.joints.push_back(ji);
    }
    const std::string foot = l["foot_link"].asString();
    leg.foot_link = r.findLink(foot);
    if (leg.foot_link < 0) l["foot_link"].fail("no link '" + foot + "' in " + r.urdf_file);
    if (r.links[leg.foot_link].collisions.empty()) {
      l["foot_link"].fail("foot link '" + foot + "' has no collision shape");
    }
    r.legs.push_back(leg);
  }

  r.stand_pose.assign(r.actuated.size(), 0.0);
  const YamlNode sp = y["stand_pose"];
  for (const auto& k : sp.keys()) {
    const int ji = r.findJoint(k);
    if (ji < 0 || !r.joints[ji].actuated()) sp[k].fail("no driven joint '" + k + "' in the URDF");
    const double v = sp[k].asDouble();
    const JointSpec& j = r.joints[ji];
    if (j.kind == JointKind::Revolute && (v < j.lower || v > j.upper)) {
      sp[k].fail("stand angle outside the joint limits");
    }
    r.stand_pose[r.actuatedIndex(ji)] = v;
  }
  r.stand_height = y["stand_height"].asDouble();
  if (r.stand_height <= 0.0) y["stand_height"].fail("must be > 0");

  if (y.has("servo")) {
    const YamlNode s = y["servo"];
    s.requireKnownKeys({"position_gain"});
    r.servo.position_gain = s.get("position_gain", r.servo.position_gain);
    if (r.servo.position_gain <= 0.0) s["position_gain"].fail("must be > 0");
  }
  if (y.has("power")) readPower(y["power"], r);
  if (y.has("scoring")) {
    const YamlNode s = y["scoring"];
    s.requireKnownKeys({"efficiency_wh_per_m", "power_w"});
    if (s.has("efficiency_wh_per_m"))
      r.scoring.efficiency_wh_per_m = scoreLimits(s["efficiency_wh_per_m"]);
    if (s.has("power_w")) r.scoring.power_w = scoreLimits(s["power_w"]);
  }
  if (y.has("sensors")) {
    const YamlNode s = y["sensors"];
    s.requireKnownKeys({"joint_position_rad", "joint_velocity_rad_s", "joint_torque_nm",
                        "foot_force_n", "imu_orientation_deg", "imu_gyro_rad_s", "imu_accel_m_s2"});
    r.noise.joint_position_rad = nonNegative(s, "joint_position_rad", 0.0);
    r.noise.joint_velocity_rad_s = nonNegative(s, "joint_velocity_rad_s", 0.0);
    r.noise.joint_torque_nm = nonNegative(s, "joint_torque_nm", 0.0);
    r.noise.foot_force_n = nonNegative(s, "foot_force_n", 0.0);
    r.noise.imu_orientation_deg = nonNegative(s, "imu_orientation_deg", 0.0);
    r.noise.imu_gyro_rad_s = nonNegative(s, "imu_gyro_rad_s", 0.0);
    r.noise.imu_accel_m_s2 = nonNegative(s, "imu_accel_m_s2", 0.0);
  }
  if (y.has("contact")) {
    const YamlNode c = y["contact"];
    c.requireKnownKeys({"foot", "body"});
    if (c.has("foot")) r.foot_contact = readContact(c["foot"]);
    if (c.has("body")) r.body_contact = readContact(c["body"]);
  }
  if (y.has("tip_over")) {
    const YamlNode t = y["tip_over"];
    t.requireKnownKeys({"max_roll_deg", "max_pitch_deg"});
    r.max_roll_deg = t.get("max_roll_deg", r.max_roll_deg);
    r.max_pitch_deg = t.get("max_pitch_deg", r.max_pitch_deg);
  }
  for (const char* k : {"behavior", "features", "library"}) {
    if (y.has(k)) r.extra.emplace(k, y[k]);
  }
  return r;
}

}  // namespace ebba
