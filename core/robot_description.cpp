#include "core/robot_description.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/input_error.h"
#include "core/number_text.h"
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

int RangeSensorSpec::rayCount() const {
  if (kind == RangeSensorKind::TofCamera) return width * height;
  return static_cast<int>(std::floor(fov_deg / resolution_deg + 1e-9)) + 1;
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

// A number of a range sensor inside [lo, hi]: required, or optional with a default.
double inRange(const YamlNode& n, const std::string& key, double lo, double hi,
               const std::string& unit) {
  const double v = n[key].asDouble();
  if (!(v >= lo && v <= hi)) {
    n[key].fail("must be in [" + formatDouble(lo) + ", " + formatDouble(hi) + "] " + unit);
  }
  return v;
}

double inRange(const YamlNode& n, const std::string& key, double def, double lo, double hi,
               const std::string& unit) {
  return n.has(key) ? inRange(n, key, lo, hi, unit) : def;
}

Eigen::Isometry3d poseOf(const YamlNode& n) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (n.has("xyz")) {
    const auto p = n["xyz"].asArray<3>();
    for (int i = 0; i < 3; ++i) {
      if (!(std::fabs(p[i]) <= 10.0)) n["xyz"].fail("coordinates must be within 10 m of the link");
    }
    t.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  if (n.has("rpy")) {  // URDF's convention: R = Rz(yaw) Ry(pitch) Rx(roll)
    const auto r = n["rpy"].asArray<3>();
    for (int i = 0; i < 3; ++i) {
      if (!(std::fabs(r[i]) <= 2.0 * M_PI)) n["rpy"].fail("angles must be within +-2 pi rad");
    }
    t.linear() = (Eigen::AngleAxisd(r[2], Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(r[1], Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(r[0], Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  }
  return t;
}

// One entry of `sensors.range`: every field checked, keys of the other sensor type refused.
RangeSensorSpec readRangeSensor(const YamlNode& n, const RobotDescription& r) {
  RangeSensorSpec s;
  s.line = n.line();
  if (!n.isMap())
    n.fail("expected a map with name, type, link, ... (see resources/robots/README.md)");
  s.name = n["name"].asString();
  if (s.name.empty() || s.name.find_first_of(" ,\t\n\"") != std::string::npos) {
    n["name"].fail("must be a non-empty name without spaces, commas or quotes");
  }
  const std::string type = n["type"].asString();
  const std::vector<std::string> common = {"name",    "type",          "link",
                                           "xyz",     "rpy",           "rate_hz",
                                           "range_m", "noise_sigma_m", "noise_sigma_per_m",
                                           "dropout"};
  std::vector<std::string> allowed = common;
  if (type == "laser") {
    s.kind = RangeSensorKind::Laser;
    for (const char* k : {"fov_deg", "resolution_deg", "tilt"}) allowed.push_back(k);
  } else if (type == "tof_camera") {
    s.kind = RangeSensorKind::TofCamera;
    for (const char* k : {"fov_deg", "image"}) allowed.push_back(k);
  } else {
    n["type"].fail("unknown sensor type '" + type + "' (laser, tof_camera)");
  }
  n.requireKnownKeys(allowed);
  const std::string link = n["link"].asString();
  s.link = r.findLink(link);
  if (s.link < 0) n["link"].fail("no link '" + link + "' in " + r.urdf_file);
  s.mount = poseOf(n);
  s.rate_hz = inRange(n, "rate_hz", 0.01, 1000.0, "Hz");
  const auto range = n["range_m"].asArray<2>();
  if (!(range[0] >= 0.0 && range[1] > range[0] && range[1] <= 1000.0)) {
    n["range_m"].fail("expected [min, max] with 0 <= min < max <= 1000 m");
  }
  s.min_range_m = range[0];
  s.max_range_m = range[1];
  s.noise_sigma_m = inRange(n, "noise_sigma_m", 0.0, 0.0, 1.0, "m");
  s.noise_sigma_per_m = inRange(n, "noise_sigma_per_m", 0.0, 0.0, 0.5, "m per m of range");
  s.dropout = inRange(n, "dropout", 0.0, 0.0, 0.99, "(a probability)");
  if (s.kind == RangeSensorKind::Laser) {
    s.fov_deg = inRange(n, "fov_deg", 0.01, 360.0, "deg");
    s.resolution_deg = inRange(n, "resolution_deg", 0.001, 360.0, "deg");
    if (s.resolution_deg > s.fov_deg) n["resolution_deg"].fail("must not exceed fov_deg");
    if (s.rayCount() > 100000) n["resolution_deg"].fail("more than 100000 rays per scan");
    if (n.has("tilt")) {
      const YamlNode t = n["tilt"];
      t.requireKnownKeys({"min_deg", "max_deg", "rate_hz"});
      s.tilt_min_deg = inRange(t, "min_deg", -90.0, 90.0, "deg");
      s.tilt_max_deg = inRange(t, "max_deg", -90.0, 90.0, "deg");
      s.tilt_rate_hz = inRange(t, "rate_hz", 0.001, 100.0, "Hz");
      if (!(s.tilt_max_deg > s.tilt_min_deg)) t["max_deg"].fail("must be > min_deg");
    }
  } else {
    const auto fov = n["fov_deg"].asArray<2>();
    if (!(fov[0] > 0.0 && fov[0] < 170.0 && fov[1] > 0.0 && fov[1] < 170.0)) {
      n["fov_deg"].fail("expected [horizontal, vertical], each in (0, 170) deg");
    }
    s.fov_h_deg = fov[0];
    s.fov_v_deg = fov[1];
    const YamlNode im = n["image"];
    if (!im.isSequence() || im.size() != 2) im.fail("expected [width, height] in pixels");
    s.width = im.at(0).asInt();
    s.height = im.at(1).asInt();
    if (s.width < 1 || s.height < 1 || s.width > 4096 || s.height > 4096 ||
        s.width * s.height > 1000000) {
      im.fail("width and height must be in [1, 4096] pixels, at most 1000000 pixels in all");
    }
  }
  return s;
}

void readRangeSensors(const YamlNode& list, RobotDescription& r) {
  if (!list.isSequence()) list.fail("expected a list of range sensors");
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    RangeSensorSpec s = readRangeSensor(list.at(i), r);
    if (!names.insert(s.name).second) {
      list.at(i)["name"].fail("a second range sensor named '" + s.name + "'");
    }
    r.range_sensors.push_back(std::move(s));
  }
}

// robot.yaml `collision_meshes`: how the URDF's collision meshes are simulated. The triangles
// (trimesh), their convex hull, or their bounding box (a fitted primitive); docs/physics.md has
// the cost of each.
void applyMeshCollision(const YamlNode& y, RobotDescription& r) {
  if (y.has("collision_meshes")) {
    const YamlNode m = y["collision_meshes"];
    const std::string v = m.asString();
    if (v == "trimesh") {
      r.mesh_collision = MeshCollision::Trimesh;
    } else if (v == "convex_hull") {
      r.mesh_collision = MeshCollision::ConvexHull;
    } else if (v == "box") {
      r.mesh_collision = MeshCollision::Box;
    } else {
      m.fail("'" + v + "' is not a way to collide meshes (trimesh, convex_hull, box)");
    }
  }
  if (r.mesh_collision == MeshCollision::Trimesh) return;
  for (LinkSpec& link : r.links) {
    for (CollisionSpec& c : link.collisions) {
      if (c.kind != CollisionKind::Mesh || !c.mesh) continue;
      if (r.mesh_collision == MeshCollision::ConvexHull) {
        try {
          c.mesh = std::make_shared<const TriangleMesh>(convexHull(
              *c.mesh, "link '" + link.name + "': collision mesh '" + c.mesh_file + "'"));
        } catch (const InputError& e) {
          y["collision_meshes"].fail(e.what());
        }
        c.convex = true;
      } else {
        const Eigen::Vector3d lo = c.mesh->boundsMin(), hi = c.mesh->boundsMax();
        c.origin = c.origin * Eigen::Translation3d(0.5 * (lo + hi));
        c.size = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-4));  // a flat mesh: 0.1 mm
        c.kind = CollisionKind::Box;
        c.mesh.reset();
      }
    }
  }
}

void readPhysics(const YamlNode& n, PhysicsSpec& p) {
  n.requireKnownKeys(
      {"step_s", "iterations", "stepper", "servo_damping", "sor", "warm_start", "sweep_order"});
  if (n.has("step_s")) {
    p.step_s = n["step_s"].asDouble();
    if (!(*p.step_s > 0.0) || *p.step_s > 0.01) n["step_s"].fail("must be in (0, 0.01] s");
  }
  if (n.has("iterations")) {
    p.iterations = n["iterations"].asInt();
    if (*p.iterations < 1 || *p.iterations > 1000) n["iterations"].fail("must be 1 .. 1000");
  }
  if (n.has("stepper")) {
    p.stepper = n["stepper"].asString();
    if (*p.stepper != "quickstep" && *p.stepper != "exact")
      n["stepper"].fail("must be quickstep or exact, got '" + *p.stepper + "'");
  }
  if (n.has("servo_damping")) {
    p.servo_damping = n["servo_damping"].asDouble();
    if (!(*p.servo_damping > 0.0) || !std::isfinite(*p.servo_damping))
      n["servo_damping"].fail("must be > 0 (N m s/rad)");
  }
  if (n.has("sor")) {
    p.sor = n["sor"].asDouble();
    if (!(*p.sor > 0.0) || *p.sor >= 2.0) n["sor"].fail("must be in (0, 2)");
  }
  if (n.has("warm_start")) {
    p.warm_start = n["warm_start"].asBool();
    // The defaults' loop is rigid (1e6 N m s/rad): the warm start needs the section's own.
    if (*p.warm_start && !(p.servo_damping && *p.servo_damping <= kWarmStartMaxServoDamping)) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "needs the compliant velocity loop: servo_damping %g or less in this section",
                    kWarmStartMaxServoDamping);
      n["warm_start"].fail(buf);
    }
  }
  if (n.has("sweep_order")) {
    p.sweep_order = n["sweep_order"].asString();
    if (*p.sweep_order != "creation" && *p.sweep_order != "trunk")
      n["sweep_order"].fail("must be creation or trunk, got '" + *p.sweep_order + "'");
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
                      "stand_height", "servo", "physics", "power", "scoring", "sensors", "contact",
                      "collision_meshes", "tip_over", "follower", "behavior", "features",
                      "library"});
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
  if (y.has("physics")) readPhysics(y["physics"], r.physics);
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
                        "foot_force_n", "imu_orientation_deg", "imu_gyro_rad_s", "imu_accel_m_s2",
                        "range"});
    r.noise.joint_position_rad = nonNegative(s, "joint_position_rad", 0.0);
    r.noise.joint_velocity_rad_s = nonNegative(s, "joint_velocity_rad_s", 0.0);
    r.noise.joint_torque_nm = nonNegative(s, "joint_torque_nm", 0.0);
    r.noise.foot_force_n = nonNegative(s, "foot_force_n", 0.0);
    r.noise.imu_orientation_deg = nonNegative(s, "imu_orientation_deg", 0.0);
    r.noise.imu_gyro_rad_s = nonNegative(s, "imu_gyro_rad_s", 0.0);
    r.noise.imu_accel_m_s2 = nonNegative(s, "imu_accel_m_s2", 0.0);
    if (s.has("range")) readRangeSensors(s["range"], r);
  }
  applyMeshCollision(y, r);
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
  if (y.has("follower")) {
    const YamlNode f = y["follower"];
    f.requireKnownKeys({"hold_cycles", "max_velocity_x"});
    r.follow_hold_cycles = f.get("hold_cycles", r.follow_hold_cycles);
    if (!(r.follow_hold_cycles >= 0.0 && r.follow_hold_cycles <= 10.0))
      f["hold_cycles"].fail("must be 0 .. 10 step cycles");
    r.follow_max_velocity_x = f.get("max_velocity_x", r.follow_max_velocity_x);
    if (!(r.follow_max_velocity_x >= RobotDescription::kMinFollowVelocity &&
          r.follow_max_velocity_x <= RobotDescription::kMaxFollowVelocity))
      f["max_velocity_x"].fail("must be " + formatDouble(RobotDescription::kMinFollowVelocity) +
                               " .. " + formatDouble(RobotDescription::kMaxFollowVelocity) +
                               " m/s");
  }
  for (const char* k : {"behavior", "features", "library"}) {
    if (y.has(k)) r.extra.emplace(k, y[k]);
  }
  rememberRobotFolder(r.name, dir);  // only a folder that loads
  return r;
}

}  // namespace ebba
