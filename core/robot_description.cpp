#include "core/robot_description.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>

#include "core/input_error.h"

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

// Collects urdfdom's error messages so the InputError can say why parsing failed.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// urdfdom 3.0 knows no <capsule>; the URDF 1.1 draft and many tools do. We read it as a
// cylinder and remember which collisions (link name, index in document order) were capsules.
std::string rewriteCapsules(const std::string& xml, std::set<std::pair<std::string, int>>& caps) {
  std::string out = xml;
  size_t pos = 0;
  while ((pos = out.find("<link", pos)) != std::string::npos) {
    const size_t end = out.find("</link>", pos);
    const size_t selfClose = out.find("/>", pos);
    const size_t tagEnd = out.find('>', pos);
    if (tagEnd == std::string::npos) break;
    const size_t nameAt = out.find("name=", pos);
    std::string name;
    if (nameAt != std::string::npos && nameAt < tagEnd) {
      const char quote = out[nameAt + 5];
      const size_t close = out.find(quote, nameAt + 6);
      name = out.substr(nameAt + 6, close - nameAt - 6);
    }
    if (end == std::string::npos || (selfClose != std::string::npos && selfClose + 1 == tagEnd)) {
      pos = tagEnd;
      continue;
    }
    int index = 0;
    size_t c = pos;
    while ((c = out.find("<collision", c)) != std::string::npos && c < end) {
      const size_t cend = out.find("</collision>", c);
      const size_t cap = out.find("<capsule", c);
      if (cap != std::string::npos && cend != std::string::npos && cap < cend) {
        out.replace(cap, 8, "<cylinder");
        caps.insert({name, index});
      }
      ++index;
      c += 10;
    }
    pos = end;
  }
  return out;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

void loadUrdf(const std::string& file, RobotDescription& r) {
  const std::string xml = readFile(file);
  std::set<std::pair<std::string, int>> capsules;
  const std::string rewritten = rewriteCapsules(xml, capsules);

  static std::mutex mutex;  // console_bridge's handler is process-global
  std::lock_guard<std::mutex> lock(mutex);
  CaptureHandler capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(rewritten);
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    std::string why = "invalid URDF";
    for (const auto& m : capture.messages) why += "; " + m;
    throw InputError(file, 0, why);
  }
  urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw InputError(file, 0, "URDF has no root link");

  // Depth-first from the root, so parents always precede children.
  std::function<void(const urdf::LinkConstSharedPtr&, int)> addLink =
      [&](const urdf::LinkConstSharedPtr& link, int parentJoint) {
        LinkSpec ls;
        ls.name = link->name;
        ls.parent_joint = parentJoint;
        if (link->inertial) {
          const auto& in = *link->inertial;
          if (!(in.mass >= 0.0) || !std::isfinite(in.mass)) {
            throw InputError(file, 0, "link '" + link->name + "': negative or invalid mass");
          }
          ls.mass = in.mass;
          const Eigen::Isometry3d o = toIsometry(in.origin);
          ls.com = o.translation();
          Eigen::Matrix3d I;
          I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
          ls.inertia = o.linear() * I * o.linear().transpose();
          if (ls.mass > 0.0) {
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(ls.inertia);
            const auto ev = es.eigenvalues();
            if (ev.minCoeff() <= 0.0 || ev(0) + ev(1) < ev(2) * (1 - 1e-9) ||
                ev(0) + ev(2) < ev(1) * (1 - 1e-9) || ev(1) + ev(2) < ev(0) * (1 - 1e-9)) {
              throw InputError(file, 0,
                               "link '" + link->name +
                                   "': inertia tensor is not physical (must be positive definite "
                                   "and satisfy the triangle inequality)");
            }
          }
        }
        for (size_t ci = 0; ci < link->collision_array.size(); ++ci) {
          const auto& col = link->collision_array[ci];
          if (!col || !col->geometry) continue;
          CollisionSpec cs;
          cs.origin = toIsometry(col->origin);
          switch (col->geometry->type) {
            case urdf::Geometry::BOX: {
              auto b = std::static_pointer_cast<urdf::Box>(col->geometry);
              cs.kind = CollisionKind::Box;
              cs.size = {b->dim.x, b->dim.y, b->dim.z};
              break;
            }
            case urdf::Geometry::SPHERE: {
              auto s = std::static_pointer_cast<urdf::Sphere>(col->geometry);
              cs.kind = CollisionKind::Sphere;
              cs.size = {s->radius, 0, 0};
              break;
            }
            case urdf::Geometry::CYLINDER: {
              auto c = std::static_pointer_cast<urdf::Cylinder>(col->geometry);
              cs.kind = capsules.count({link->name, static_cast<int>(ci)})
                            ? CollisionKind::Capsule
                            : CollisionKind::Cylinder;
              cs.size = {c->radius, c->length, 0};
              break;
            }
            case urdf::Geometry::MESH:
              throw InputError(file, 0,
                               "link '" + link->name +
                                   "': mesh collision shapes are not supported; use box, "
                                   "cylinder, sphere or capsule");
          }
          if (cs.size.x() <= 0.0 || cs.size.minCoeff() < 0.0) {
            throw InputError(file, 0, "link '" + link->name + "': collision shape with size <= 0");
          }
          if (!link->visual_array.empty() && link->visual_array[0]->material) {
            const auto& c = link->visual_array[0]->material->color;
            if (c.r + c.g + c.b > 0.0f) cs.rgba = {c.r, c.g, c.b, c.a};
          }
          ls.collisions.push_back(cs);
        }
        const int index = static_cast<int>(r.links.size());
        r.links.push_back(ls);
        if (parentJoint >= 0) r.joints[parentJoint].child_link = index;
        for (const auto& child : link->child_links) {
          const urdf::JointConstSharedPtr& uj = child->parent_joint;
          JointSpec js;
          js.name = uj->name;
          js.parent_link = index;
          js.origin = toIsometry(uj->parent_to_joint_origin_transform);
          switch (uj->type) {
            case urdf::Joint::REVOLUTE:
              js.kind = JointKind::Revolute;
              break;
            case urdf::Joint::CONTINUOUS:
              js.kind = JointKind::Continuous;
              break;
            case urdf::Joint::FIXED:
              js.kind = JointKind::Fixed;
              break;
            default:
              throw InputError(file, 0,
                               "joint '" + uj->name +
                                   "': only revolute, continuous and fixed joints are supported");
          }
          if (js.actuated()) {
            Eigen::Vector3d ax(uj->axis.x, uj->axis.y, uj->axis.z);
            if (ax.norm() < 1e-9) throw InputError(file, 0, "joint '" + uj->name + "': zero axis");
            js.axis = ax.normalized();
            if (!uj->limits) {
              throw InputError(file, 0, "joint '" + uj->name + "': missing <limit>");
            }
            js.lower = uj->limits->lower;
            js.upper = uj->limits->upper;
            js.effort = uj->limits->effort;
            js.velocity = uj->limits->velocity;
            if (js.kind == JointKind::Revolute && !(js.lower < js.upper)) {
              throw InputError(file, 0, "joint '" + uj->name + "': limit lower >= upper");
            }
            if (!(js.effort > 0.0) || !(js.velocity > 0.0)) {
              throw InputError(file, 0,
                               "joint '" + uj->name +
                                   "': a driven joint needs effort > 0 and velocity > 0 limits");
            }
            if (uj->dynamics) {
              js.damping = uj->dynamics->damping;
              js.friction = uj->dynamics->friction;
            }
          }
          const int ji = static_cast<int>(r.joints.size());
          r.joints.push_back(js);
          r.links[index].child_joints.push_back(ji);
          addLink(child, ji);
        }
      };
  addLink(root, -1);
  if (r.links[0].mass <= 0.0) {
    throw InputError(file, 0, "root link '" + root->name + "' needs an <inertial> with mass > 0");
  }
  for (const auto& j : r.joints) {
    if (j.actuated() && r.links[j.child_link].mass <= 0.0) {
      throw InputError(file, 0,
                       "link '" + r.links[j.child_link].name + "' is moved by joint '" + j.name +
                           "' but has no mass");
    }
  }
}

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

}  // namespace

RobotDescription loadRobotDescription(const std::string& dir) {
  RobotDescription r;
  r.dir = dir;
  r.yaml_file = (fs::path(dir) / "robot.yaml").string();
  const YamlNode y = YamlNode::loadFile(r.yaml_file);
  y.requireKnownKeys({"name", "description", "urdf", "base_link", "legs", "stand_pose",
                      "stand_height", "servo", "power", "sensors", "contact", "tip_over",
                      "behavior", "features", "library"});
  r.name = y["name"].asString();
  r.description = y.get("description", "");
  r.urdf_file = (fs::path(dir) / y["urdf"].asString()).string();
  loadUrdf(r.urdf_file, r);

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
  if (y.has("power")) {
    const YamlNode p = y["power"];
    p.requireKnownKeys({"electronics_w", "copper_loss_w_per_nm2"});
    r.power.electronics_w = nonNegative(p, "electronics_w", 0.0);
    r.power.copper_loss_w_per_nm2 = nonNegative(p, "copper_loss_w_per_nm2", 0.0);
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
