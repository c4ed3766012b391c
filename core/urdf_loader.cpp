#include "core/urdf_loader.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/input_error.h"
#include "core/mesh_file.h"
#include "core/number_text.h"
#include "core/text.h"

namespace fs = std::filesystem;

namespace ebba {

namespace {

// Collects urdfdom's error messages so the InputError can say why parsing failed.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

}  // namespace

void checkXmlDepth(const std::string& xml, const std::string& file, int max_depth,
                   const std::string& needed) {
  int depth = 0, line = 1;
  const size_t n = xml.size();
  auto skipTo = [&](size_t from, const char* end) {
    const size_t e = xml.find(end, from);
    const size_t stop = e == std::string::npos ? n : e + std::char_traits<char>::length(end);
    for (size_t k = from; k < stop; ++k) line += xml[k] == '\n';
    return stop;
  };
  size_t i = 0;
  while (i < n) {
    const char c = xml[i];
    if (c == '\n') ++line;
    if (c != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skipTo(i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skipTo(i + 9, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      i = skipTo(i + 2, "?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      i = skipTo(i + 2, ">");
    } else if (xml.compare(i, 2, "</") == 0) {
      --depth;
      i = skipTo(i + 2, ">");
    } else {
      // An element start tag: find its end outside quotes; "/>" closes it at once.
      size_t k = i + 1;
      char quote = 0;
      for (; k < n; ++k) {
        const char d = xml[k];
        if (d == '\n') ++line;
        if (quote) {
          if (d == quote) quote = 0;
        } else if (d == '"' || d == '\'') {
          quote = d;
        } else if (d == '>') {
          break;
        }
      }
      const bool selfClosing = k < n && k > i + 1 && xml[k - 1] == '/';
      if (!selfClosing && ++depth > max_depth) {
        throw InputError(
            file, line,
            "XML elements nested deeper than " + std::to_string(max_depth) + " levels; " + needed);
      }
      i = k + 1;
    }
  }
}

namespace {

// Strict number parsing for attribute values: the whole text (surrounding white space
// allowed), finite, and independent of the locale (a URDF says 0.5 on a German desktop too).
std::optional<double> number(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\n\r");
  if (b == std::string::npos) return std::nullopt;
  const size_t e = s.find_last_not_of(" \t\n\r");
  const std::optional<double> v = parseDouble(std::string_view(s).substr(b, e - b + 1));
  if (!v || !std::isfinite(*v)) return std::nullopt;
  return v;
}

std::optional<std::vector<double>> numbers(const std::string& s, size_t count) {
  std::istringstream in(s);
  std::vector<double> out;
  std::string tok;
  while (in >> tok) {
    const auto v = number(tok);
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

const char* attr(const TiXmlElement* e, const char* name) {
  return e->Attribute(name);
}

// What the XML pass learns for the model pass: element lines, which collisions were capsules
// (urdfdom 3.0 knows no <capsule>; the URDF 1.1 draft and many tools do: read as cylinders),
// and how many visuals and collisions each link declares (urdfdom must keep them all).
struct XmlIndex {
  std::map<std::string, int> link_line, joint_line;
  std::map<std::string, std::vector<int>> collision_line, visual_line;
  std::set<std::pair<std::string, int>> capsule_collision, capsule_visual;
};

class XmlChecker {
 public:
  XmlChecker(const std::string& file, XmlIndex& index) : file_(file), index_(index) {}

  [[noreturn]] void fail(const TiXmlNode* n, const std::string& why) const {
    throw InputError(file_, n ? n->Row() : 0, why);
  }

  // Unexpanded xacro: a URDF never contains xacro elements or ${...} / $(...) substitutions.
  void rejectXacro(const TiXmlElement* e) const {
    const std::string v = e->ValueStr();
    if (v.rfind("xacro:", 0) == 0) {
      fail(e, "<" + v + "> is xacro, not URDF: run `xacro " + fs::path(file_).filename().string() +
                  " > robot.urdf` first and load its output");
    }
    for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string s = a->ValueStr();
      if (s.find("${") != std::string::npos || s.find("$(") != std::string::npos) {
        fail(e, "attribute " + std::string(a->Name()) + "=\"" + s +
                    "\" is a xacro expression: run xacro on the file first and load its output");
      }
    }
    for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      rejectXacro(c);
    }
  }

  double positive(const TiXmlElement* e, const char* name, const std::string& what) const {
    const char* a = attr(e, name);
    if (!a) fail(e, what + ": <" + e->ValueStr() + "> needs a " + name);
    const auto v = number(a);
    if (!v || *v <= 0.0) {
      fail(e,
           what + ": <" + e->ValueStr() + "> " + name + " must be a number > 0, got '" + a + "'");
    }
    return *v;
  }

  void checkVector(const TiXmlElement* e, const char* name, const std::string& what) const {
    if (const char* a = attr(e, name); a && !numbers(a, 3)) {
      fail(e, what + ": <" + e->ValueStr() + "> " + name + " must be 3 finite numbers, got '" + a +
                  "'");
    }
  }

  void checkOrigin(const TiXmlElement* parent, const std::string& what) const {
    if (const TiXmlElement* o = parent->FirstChildElement("origin")) {
      checkVector(o, "xyz", what);
      checkVector(o, "rpy", what);
    }
  }

  // One <visual> or <collision>: returns whether its geometry is a capsule.
  bool checkGeometry(const TiXmlElement* holder, const std::string& what) const {
    checkOrigin(holder, what);
    const TiXmlElement* g = holder->FirstChildElement("geometry");
    if (!g) fail(holder, what + ": <" + holder->ValueStr() + "> without <geometry>");
    const TiXmlElement* s = g->FirstChildElement();
    if (!s) fail(g, what + ": empty <geometry>");
    if (s->NextSiblingElement())
      fail(s->NextSiblingElement(), what + ": <geometry> with two shapes");
    const std::string kind = s->ValueStr();
    if (kind == "box") {
      const char* size = attr(s, "size");
      if (!size) fail(s, what + ": <box> needs a size");
      const auto v = numbers(size, 3);
      if (!v || (*v)[0] <= 0.0 || (*v)[1] <= 0.0 || (*v)[2] <= 0.0) {
        fail(s, what + ": <box> size must be 3 finite numbers > 0, got '" + size + "'");
      }
    } else if (kind == "sphere") {
      positive(s, "radius", what);
    } else if (kind == "cylinder" || kind == "capsule") {
      positive(s, "radius", what);
      positive(s, "length", what);
    } else if (kind == "mesh") {
      const char* f = attr(s, "filename");
      if (!f || !*f) fail(s, what + ": <mesh> needs a filename");
      if (const char* sc = attr(s, "scale")) {
        const auto v = numbers(sc, 3);
        if (!v || (*v)[0] == 0.0 || (*v)[1] == 0.0 || (*v)[2] == 0.0) {
          fail(s, what + ": <mesh> scale must be 3 finite non-zero numbers, got '" + sc + "'");
        }
      }
    } else {
      fail(s, what + ": unknown geometry <" + kind + "> (box, sphere, cylinder, capsule, mesh)");
    }
    return kind == "capsule";
  }

  void checkLink(TiXmlElement* link) const {
    const char* name = attr(link, "name");
    if (!name || !*name) fail(link, "<link> without a name");
    const std::string what = "link '" + std::string(name) + "'";
    if (!index_.link_line.emplace(name, link->Row()).second) fail(link, what + " defined twice");
    if (const TiXmlElement* in = link->FirstChildElement("inertial")) {
      checkOrigin(in, what);
      const TiXmlElement* m = in->FirstChildElement("mass");
      const char* mv = m ? attr(m, "value") : nullptr;
      const auto mass = mv ? number(mv) : std::nullopt;
      if (!mass || *mass < 0.0) {
        fail(m ? m : in, what + ": <inertial> needs <mass value> >= 0, got '" +
                             std::string(mv ? mv : "") + "'");
      }
      const TiXmlElement* i = in->FirstChildElement("inertia");
      for (const char* k : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) {
        const char* v = i ? attr(i, k) : nullptr;
        if (v && !number(v)) fail(i, what + ": <inertia> " + k + " is not a number: '" + v + "'");
      }
    }
    int ci = 0, vi = 0;
    for (TiXmlElement* c = link->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (c->ValueStr() == "collision") {
        if (checkGeometry(c, what)) {
          index_.capsule_collision.insert({name, ci});
          c->FirstChildElement("geometry")->FirstChildElement()->SetValue("cylinder");
        }
        index_.collision_line[name].push_back(c->Row());
        ++ci;
      } else if (c->ValueStr() == "visual") {
        if (checkGeometry(c, what)) {
          index_.capsule_visual.insert({name, vi});
          c->FirstChildElement("geometry")->FirstChildElement()->SetValue("cylinder");
        }
        index_.visual_line[name].push_back(c->Row());
        ++vi;
      }
    }
  }

  void checkJoint(const TiXmlElement* joint) const {
    const char* name = attr(joint, "name");
    if (!name || !*name) fail(joint, "<joint> without a name");
    const std::string what = "joint '" + std::string(name) + "'";
    if (!index_.joint_line.emplace(name, joint->Row()).second) fail(joint, what + " defined twice");
    const char* type = attr(joint, "type");
    const std::string t = type ? type : "";
    if (t != "revolute" && t != "continuous" && t != "fixed") {
      fail(joint, what + ": type '" + t +
                      "' is not supported (revolute, continuous and fixed joints are)");
    }
    checkOrigin(joint, what);
    if (const TiXmlElement* a = joint->FirstChildElement("axis")) checkVector(a, "xyz", what);
    if (const TiXmlElement* l = joint->FirstChildElement("limit")) {
      for (const char* k : {"lower", "upper", "effort", "velocity"}) {
        const char* v = attr(l, k);
        if (v && !number(v))
          fail(l, what + ": <limit> " + k + " is not a finite number: '" + v + "'");
      }
    }
  }

  void check(TiXmlElement* robot) const {
    rejectXacro(robot);
    for (TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (e->ValueStr() == "link") checkLink(e);
      if (e->ValueStr() == "joint") checkJoint(e);
    }
  }

 private:
  std::string file_;
  XmlIndex& index_;
};

// Checks the document and returns the text urdfdom is given (capsules renamed to cylinders).
std::string preflight(const std::string& xml, const std::string& file, XmlIndex& index) {
  checkXmlDepth(xml, file, kMaxUrdfDepth, "a URDF needs 5");
  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    throw InputError(file, doc.ErrorRow(),
                     std::string("invalid URDF: XML error: ") + doc.ErrorDesc());
  }
  TiXmlElement* robot = doc.RootElement();
  if (!robot) throw InputError(file, 0, "invalid URDF: no root element");
  if (robot->ValueStr() != "robot") {
    throw InputError(file, robot->Row(),
                     "invalid URDF: the root element is <" + robot->ValueStr() + ">, not <robot>");
  }
  XmlChecker(file, index).check(robot);
  TiXmlPrinter printer;
  doc.Accept(&printer);
  return printer.Str();
}

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

bool packageXmlNames(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  const fs::path px = dir / "package.xml";
  if (!fs::is_regular_file(px, ec)) return false;
  std::ifstream in(px);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  const size_t a = s.find("<name>");
  const size_t b = a == std::string::npos ? a : s.find("</name>", a);
  if (b == std::string::npos) return false;
  std::string n = s.substr(a + 6, b - a - 6);
  const auto ws = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!n.empty() && ws(n.back())) n.pop_back();
  while (!n.empty() && ws(n.front())) n.erase(n.begin());
  return n == name;
}

bool isPackage(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  return packageXmlNames(dir, name) || (dir.filename() == name && !fs::exists(dir / "package.xml"));
}

std::optional<fs::path> findPackage(const std::string& name, const std::string& urdf_file,
                                    const std::vector<std::string>& package_path) {
  std::error_code ec;
  for (const std::string& d : package_path) {
    const fs::path root(d);
    if (!fs::is_directory(root, ec)) continue;
    if (isPackage(root, name)) return root;
    if (isPackage(root / name, name)) return root / name;
    // A workspace: packages one or two levels down (src/NAME, robots/NAME_description).
    for (const auto& e1 : fs::directory_iterator(root, ec)) {
      if (!e1.is_directory(ec)) continue;
      if (isPackage(e1.path(), name)) return e1.path();
      for (const auto& e2 : fs::directory_iterator(e1.path(), ec)) {
        if (e2.is_directory(ec) && isPackage(e2.path(), name)) return e2.path();
      }
    }
  }
  for (fs::path p = fs::absolute(urdf_file, ec).parent_path(); !p.empty() && p != p.root_path();
       p = p.parent_path()) {
    if (p.filename() == name || packageXmlNames(p, name)) return p;
  }
  return std::nullopt;
}

}  // namespace

std::string resolveMeshUri(const std::string& uri, const std::string& urdf_file,
                           const std::vector<std::string>& package_path) {
  const fs::path urdfDir = fs::path(urdf_file).parent_path();
  fs::path p;
  if (uri.rfind("package://", 0) == 0) {
    const std::string rest = uri.substr(10);
    const size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    if (name.empty() || slash == std::string::npos) {
      throw std::runtime_error("'" + uri + "' is not package://NAME/PATH");
    }
    const auto pkg = findPackage(name, urdf_file, package_path);
    if (!pkg) {
      std::string searched;
      for (const auto& d : package_path) searched += (searched.empty() ? "" : ", ") + d;
      throw std::runtime_error("cannot resolve '" + uri + "': no package '" + name +
                               "' in the package path (" +
                               (searched.empty() ? std::string("empty") : searched) +
                               ") nor above the URDF; give --package-path DIR or set "
                               "ROS_PACKAGE_PATH");
    }
    p = *pkg / rest.substr(slash + 1);
  } else if (uri.rfind("file://", 0) == 0) {
    const std::string rest = uri.substr(7);
    p = fs::path(rest).is_absolute() ? fs::path(rest) : urdfDir / rest;
  } else if (uri.find("://") != std::string::npos) {
    throw std::runtime_error("'" + uri +
                             "': only package://, file:// and plain paths are supported");
  } else {
    p = fs::path(uri).is_absolute() ? fs::path(uri) : urdfDir / uri;
  }
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    throw std::runtime_error("'" + uri + "' resolves to '" + p.string() +
                             "', which does not exist");
  }
  return fs::absolute(p, ec).lexically_normal().string();
}

void loadUrdfInto(const std::string& file, const std::vector<std::string>& package_path,
                  RobotDescription& r) {
  r.urdf_file = file;
  const std::string xml = readWholeFile(file);
  XmlIndex index;
  const std::string checked = preflight(xml, file, index);

  urdf::ModelInterfaceSharedPtr model;
  std::vector<std::string> messages;
  {
    static std::mutex mutex;  // console_bridge's handler is process-global
    std::lock_guard<std::mutex> lock(mutex);
    CaptureHandler capture;
    console_bridge::useOutputHandler(&capture);
    model = urdf::parseURDF(checked);
    console_bridge::restorePreviousOutputHandler();
    messages = capture.messages;
  }
  if (!model) {
    std::string why = "invalid URDF";
    for (const auto& m : messages) why += "; " + m;
    throw InputError(file, 0, why);
  }
  urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw InputError(file, 0, "URDF has no root link");

  auto linkLine = [&](const std::string& n) {
    const auto it = index.link_line.find(n);
    return it == index.link_line.end() ? 0 : it->second;
  };
  auto jointLine = [&](const std::string& n) {
    const auto it = index.joint_line.find(n);
    return it == index.joint_line.end() ? 0 : it->second;
  };

  // Depth-first from the root, so parents always precede children.
  std::function<void(const urdf::LinkConstSharedPtr&, int)> addLink =
      [&](const urdf::LinkConstSharedPtr& link, int parentJoint) {
        LinkSpec ls;
        ls.name = link->name;
        ls.line = linkLine(link->name);
        ls.parent_joint = parentJoint;
        const std::string what = "link '" + link->name + "'";
        if (link->inertial) {
          const auto& in = *link->inertial;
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
              throw InputError(file, ls.line,
                               what +
                                   ": inertia tensor is not physical (must be positive definite "
                                   "and satisfy the triangle inequality)");
            }
          }
        }
        const auto& declared = index.collision_line[link->name];
        if (link->collision_array.size() != declared.size()) {
          throw InputError(file, ls.line,
                           what + ": urdfdom kept " + std::to_string(link->collision_array.size()) +
                               " of its " + std::to_string(declared.size()) +
                               " <collision> elements");
        }
        for (size_t ci = 0; ci < link->collision_array.size(); ++ci) {
          const auto& col = link->collision_array[ci];
          const int line = declared[ci];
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
              cs.kind = index.capsule_collision.count({link->name, static_cast<int>(ci)})
                            ? CollisionKind::Capsule
                            : CollisionKind::Cylinder;
              cs.size = {c->radius, c->length, 0};
              break;
            }
            case urdf::Geometry::MESH: {
              auto m = std::static_pointer_cast<urdf::Mesh>(col->geometry);
              cs.kind = CollisionKind::Mesh;
              try {
                cs.mesh_file = resolveMeshUri(m->filename, file, package_path);
              } catch (const std::runtime_error& e) {
                throw InputError(file, line, what + ": collision mesh " + e.what());
              }
              TriangleMesh mesh;
              try {
                mesh = readMeshFile(cs.mesh_file);
              } catch (const InputError& e) {
                throw InputError(file, line,
                                 what + ": collision mesh '" + m->filename + "': " + e.what());
              }
              const Eigen::Vector3d scale(m->scale.x, m->scale.y, m->scale.z);
              for (auto& v : mesh.vertices) v = v.cwiseProduct(scale);
              // A negative scale mirrors the mesh: keep its triangles counter-clockwise.
              if (scale.x() * scale.y() * scale.z() < 0.0) {
                for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
              }
              cs.mesh_scale = scale;
              cs.size = mesh.boundsMax() - mesh.boundsMin();
              cs.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
              break;
            }
          }
          if (!link->visual_array.empty() && link->visual_array[0]->material) {
            const auto& c = link->visual_array[0]->material->color;
            if (c.r + c.g + c.b > 0.0f) cs.rgba = {c.r, c.g, c.b, c.a};
          }
          ls.collisions.push_back(cs);
        }
        const auto& vdeclared = index.visual_line[link->name];
        if (link->visual_array.size() != vdeclared.size()) {
          throw InputError(file, ls.line,
                           what + ": urdfdom kept " + std::to_string(link->visual_array.size()) +
                               " of its " + std::to_string(vdeclared.size()) +
                               " <visual> elements");
        }
        for (size_t vi = 0; vi < link->visual_array.size(); ++vi) {
          const auto& vis = link->visual_array[vi];
          VisualSpec vs;
          vs.origin = toIsometry(vis->origin);
          if (vis->material) {
            const auto& c = vis->material->color;
            vs.rgba = Eigen::Vector4f(c.r, c.g, c.b, c.a);
          }
          switch (vis->geometry->type) {
            case urdf::Geometry::BOX: {
              auto b = std::static_pointer_cast<urdf::Box>(vis->geometry);
              vs.kind = VisualKind::Box;
              vs.size = {b->dim.x, b->dim.y, b->dim.z};
              break;
            }
            case urdf::Geometry::SPHERE:
              vs.kind = VisualKind::Sphere;
              vs.size = {std::static_pointer_cast<urdf::Sphere>(vis->geometry)->radius, 0, 0};
              break;
            case urdf::Geometry::CYLINDER: {
              auto c = std::static_pointer_cast<urdf::Cylinder>(vis->geometry);
              vs.kind = index.capsule_visual.count({link->name, static_cast<int>(vi)})
                            ? VisualKind::Capsule
                            : VisualKind::Cylinder;
              vs.size = {c->radius, c->length, 0};
              break;
            }
            case urdf::Geometry::MESH: {
              auto m = std::static_pointer_cast<urdf::Mesh>(vis->geometry);
              vs.kind = VisualKind::Mesh;
              vs.mesh_scale = {m->scale.x, m->scale.y, m->scale.z};
              try {
                vs.mesh_file = resolveMeshUri(m->filename, file, package_path);
              } catch (const std::runtime_error& e) {
                throw InputError(file, vdeclared[vi], what + ": visual mesh " + e.what());
              }
              break;
            }
          }
          ls.visuals.push_back(vs);
        }
        const int li = static_cast<int>(r.links.size());
        r.links.push_back(ls);
        if (parentJoint >= 0) r.joints[parentJoint].child_link = li;
        for (const auto& child : link->child_links) {
          const urdf::JointConstSharedPtr& uj = child->parent_joint;
          JointSpec js;
          js.name = uj->name;
          js.line = jointLine(uj->name);
          js.parent_link = li;
          js.origin = toIsometry(uj->parent_to_joint_origin_transform);
          const std::string jwhat = "joint '" + uj->name + "'";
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
              throw InputError(
                  file, js.line,
                  jwhat + ": only revolute, continuous and fixed joints are supported");
          }
          if (js.actuated()) {
            Eigen::Vector3d ax(uj->axis.x, uj->axis.y, uj->axis.z);
            if (ax.norm() < 1e-9) throw InputError(file, js.line, jwhat + ": zero axis");
            js.axis = ax.normalized();
            if (!uj->limits) throw InputError(file, js.line, jwhat + ": missing <limit>");
            js.lower = uj->limits->lower;
            js.upper = uj->limits->upper;
            js.effort = uj->limits->effort;
            js.velocity = uj->limits->velocity;
            if (js.kind == JointKind::Revolute && !(js.lower < js.upper)) {
              throw InputError(file, js.line, jwhat + ": limit lower >= upper");
            }
            if (!(js.effort > 0.0) || !(js.velocity > 0.0)) {
              throw InputError(file, js.line,
                               jwhat + ": a driven joint needs effort > 0 and velocity > 0 limits");
            }
            if (uj->dynamics) {
              js.damping = uj->dynamics->damping;
              js.friction = uj->dynamics->friction;
            }
          }
          const int ji = static_cast<int>(r.joints.size());
          r.joints.push_back(js);
          r.links[li].child_joints.push_back(ji);
          addLink(child, ji);
        }
      };
  addLink(root, -1);

  // Links on fixed joints form one rigid body with their parent (as in Gazebo and PyBullet):
  // a massless link is fine as long as its rigid body has mass, e.g. the usual massless ROS
  // root `base` fixed to the `trunk` that carries the mass.
  const size_t nl = r.links.size();
  std::vector<int> group(nl, -1);
  std::vector<double> groupMass(nl, 0.0);
  for (size_t l = 0; l < nl; ++l) {
    const int pj = r.links[l].parent_joint;
    group[l] =
        (pj < 0 || r.joints[pj].actuated()) ? static_cast<int>(l) : group[r.joints[pj].parent_link];
    groupMass[group[l]] += r.links[l].mass;
  }
  for (size_t l = 0; l < nl; ++l) {
    if (group[l] != static_cast<int>(l) || groupMass[l] > 0.0) continue;
    const LinkSpec& ls = r.links[l];
    if (ls.parent_joint < 0) {
      throw InputError(file, ls.line,
                       "root link '" + ls.name +
                           "' and the links fixed to it have no mass: give one of them an "
                           "<inertial> with mass > 0");
    }
    const JointSpec& j = r.joints[ls.parent_joint];
    throw InputError(file, ls.line,
                     "link '" + ls.name + "' is moved by joint '" + j.name +
                         "' but has no mass (nor any link fixed to it)");
  }
}

}  // namespace ebba
