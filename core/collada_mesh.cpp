// COLLADA (.dae) triangle meshes for collision shapes: the geometries of the file's visual scene
// (nodes with matrix, translate, rotate and scale, instance_geometry and instance_node), their
// triangles, polylist and polygons primitives, in the asset's unit. Materials, normals and
// texture coordinates are ignored; up_axis is ignored as the 3D view ignores it (osgDB's
// "noRotation"), so the collision shape and the drawn mesh agree.
#include <tinyxml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "core/input_error.h"
#include "core/mesh_file.h"
#include "core/number_text.h"
#include "core/units.h"
#include "core/urdf_loader.h"

namespace ebba {

namespace {

constexpr int kMaxColladaDepth = 64;

class Collada {
 public:
  Collada(const std::string& path, const TiXmlElement* root) : path_(path), root_(root) {}

  TriangleMesh read() {
    double meter = 1.0;
    if (const TiXmlElement* unit = child(child(root_, "asset"), "unit")) {
      if (const char* m = unit->Attribute("meter")) meter = positive(unit, m);
    }
    const TiXmlElement* scene = visualScene();
    if (scene) {
      for (const TiXmlElement* n = scene->FirstChildElement("node"); n;
           n = n->NextSiblingElement("node")) {
        addNode(n, Eigen::Affine3d(Eigen::Scaling(meter)), 0);
      }
    } else {
      // No scene: every geometry as it is.
      for (const TiXmlElement* g = firstOf(child(root_, "library_geometries"), "geometry"); g;
           g = g->NextSiblingElement("geometry")) {
        addGeometry(g, Eigen::Affine3d(Eigen::Scaling(meter)));
      }
    }
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void fail(const TiXmlNode* n, const std::string& why) const {
    throw InputError(path_, n ? n->Row() : 0, why);
  }

  static const TiXmlElement* child(const TiXmlElement* e, const char* name) {
    return e ? e->FirstChildElement(name) : nullptr;
  }
  static const TiXmlElement* firstOf(const TiXmlElement* e, const char* name) {
    return e ? e->FirstChildElement(name) : nullptr;
  }

  double positive(const TiXmlElement* e, const char* text) const {
    const auto v = parseDouble(text);
    if (!v || !std::isfinite(*v) || *v <= 0.0) {
      fail(e, "<" + e->ValueStr() + "> needs a positive number, got '" + text + "'");
    }
    return *v;
  }

  std::vector<double> numbers(const TiXmlElement* e) const {
    std::vector<double> v;
    std::istringstream in(e->GetText() ? e->GetText() : "");
    for (std::string w; in >> w;) {
      const auto x = parseDouble(w);
      if (!x || !std::isfinite(*x)) fail(e, "'" + w + "' is not a finite number");
      v.push_back(*x);
    }
    return v;
  }

  std::vector<long long> integers(const TiXmlElement* e) const {
    std::vector<long long> v;
    std::istringstream in(e->GetText() ? e->GetText() : "");
    for (std::string w; in >> w;) {
      const auto x = parseInteger(w);
      if (!x || *x < 0) fail(e, "'" + w + "' is not an index");
      v.push_back(*x);
    }
    return v;
  }

  // An element by its id among the children (at any depth) of `under`.
  const TiXmlElement* byId(const TiXmlElement* under, const std::string& id) const {
    if (!under) return nullptr;
    for (const TiXmlElement* e = under->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (const char* i = e->Attribute("id"); i && id == i) return e;
      if (const TiXmlElement* d = byId(e, id)) return d;
    }
    return nullptr;
  }

  static std::string local(const TiXmlElement* e, const char* attr) {
    const char* u = e->Attribute(attr);
    std::string s = u ? u : "";
    return !s.empty() && s[0] == '#' ? s.substr(1) : s;
  }

  const TiXmlElement* visualScene() const {
    const TiXmlElement* lib = child(root_, "library_visual_scenes");
    if (const TiXmlElement* inst = child(child(root_, "scene"), "instance_visual_scene")) {
      const std::string id = local(inst, "url");
      const TiXmlElement* s = byId(lib, id);
      if (!s) fail(inst, "instance_visual_scene names '#" + id + "', which the file lacks");
      return s;
    }
    return firstOf(lib, "visual_scene");
  }

  Eigen::Affine3d nodeTransform(const TiXmlElement* node) const {
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    for (const TiXmlElement* e = node->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string k = e->ValueStr();
      if (k != "matrix" && k != "translate" && k != "rotate" && k != "scale") continue;
      const std::vector<double> v = numbers(e);
      const size_t need = k == "matrix" ? 16 : k == "rotate" ? 4 : 3;
      if (v.size() != need) {
        fail(e, "<" + k + "> needs " + std::to_string(need) + " numbers, got " +
                    std::to_string(v.size()));
      }
      if (k == "matrix") {  // row-major
        Eigen::Matrix4d m;
        for (int r = 0; r < 4; ++r) {
          for (int c = 0; c < 4; ++c) m(r, c) = v[4 * r + c];
        }
        t = t * Eigen::Affine3d(m);
      } else if (k == "translate") {
        t = t * Eigen::Translation3d(v[0], v[1], v[2]);
      } else if (k == "rotate") {
        const Eigen::Vector3d axis(v[0], v[1], v[2]);
        if (axis.norm() > 0.0) {
          t = t * Eigen::AngleAxisd(deg2rad(v[3]), axis.normalized());
        }
      } else {
        t = t * Eigen::Scaling(v[0], v[1], v[2]);
      }
    }
    return t;
  }

  void addNode(const TiXmlElement* node, const Eigen::Affine3d& parent, int depth) {
    if (depth > kMaxColladaDepth) fail(node, "nodes nested (or instanced) too deeply: a cycle?");
    const Eigen::Affine3d t = parent * nodeTransform(node);
    for (const TiXmlElement* e = node->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string k = e->ValueStr();
      if (k == "instance_geometry") {
        const std::string id = local(e, "url");
        const TiXmlElement* g = byId(child(root_, "library_geometries"), id);
        if (!g) fail(e, "instance_geometry names '#" + id + "', which the file lacks");
        addGeometry(g, t);
      } else if (k == "instance_node") {
        const std::string id = local(e, "url");
        const TiXmlElement* n = byId(child(root_, "library_nodes"), id);
        if (!n) fail(e, "instance_node names '#" + id + "', which the file lacks");
        addNode(n, t, depth + 1);
      } else if (k == "node") {
        addNode(e, t, depth + 1);
      }
    }
  }

  // The positions (3 per vertex) of a <vertices> element's POSITION source.
  std::vector<double> positions(const TiXmlElement* mesh, const std::string& vertices_id) const {
    const TiXmlElement* vertices = byId(mesh, vertices_id);
    if (!vertices || vertices->ValueStr() != "vertices") {
      fail(mesh, "a primitive's VERTEX input names '#" + vertices_id + "', which the mesh lacks");
    }
    for (const TiXmlElement* in = vertices->FirstChildElement("input"); in;
         in = in->NextSiblingElement("input")) {
      const char* sem = in->Attribute("semantic");
      if (!sem || std::string(sem) != "POSITION") continue;
      const std::string sid = local(in, "source");
      const TiXmlElement* src = byId(mesh, sid);
      const TiXmlElement* arr = src ? src->FirstChildElement("float_array") : nullptr;
      if (!arr) fail(in, "POSITION names '#" + sid + "', which has no float_array");
      const TiXmlElement* acc = child(child(src, "technique_common"), "accessor");
      int stride = 3;
      if (acc && acc->Attribute("stride")) {
        const auto s = parseInteger(acc->Attribute("stride"));
        if (!s || *s < 3) fail(acc, "a position accessor needs stride >= 3");
        stride = static_cast<int>(*s);
      }
      const std::vector<double> raw = numbers(arr);
      std::vector<double> xyz;
      for (size_t i = 0; i + 2 < raw.size(); i += static_cast<size_t>(stride)) {
        xyz.insert(xyz.end(), {raw[i], raw[i + 1], raw[i + 2]});
      }
      return xyz;
    }
    fail(vertices, "<vertices> has no POSITION input");
  }

  void addGeometry(const TiXmlElement* geometry, const Eigen::Affine3d& t) {
    const TiXmlElement* mesh = geometry->FirstChildElement("mesh");
    if (!mesh) return;  // splines, convex_mesh: nothing to collide with here
    for (const TiXmlElement* prim = mesh->FirstChildElement(); prim;
         prim = prim->NextSiblingElement()) {
      const std::string kind = prim->ValueStr();
      if (kind != "triangles" && kind != "polylist" && kind != "polygons") {
        if (kind == "trifans" || kind == "tristrips") {
          fail(prim, "COLLADA <" + kind + "> is not read; export triangles");
        }
        continue;  // source, vertices, lines, extra
      }
      int stride = 0, vertex_offset = -1;
      std::string vertices_id;
      for (const TiXmlElement* in = prim->FirstChildElement("input"); in;
           in = in->NextSiblingElement("input")) {
        const auto off = parseInteger(in->Attribute("offset") ? in->Attribute("offset") : "0");
        if (!off || *off < 0 || *off > 64) fail(in, "an input needs an offset in [0, 64]");
        stride = std::max(stride, static_cast<int>(*off) + 1);
        const char* sem = in->Attribute("semantic");
        if (sem && std::string(sem) == "VERTEX") {
          vertex_offset = static_cast<int>(*off);
          vertices_id = local(in, "source");
        }
      }
      if (vertex_offset < 0) fail(prim, "<" + kind + "> has no VERTEX input");
      const std::vector<double> xyz = positions(mesh, vertices_id);
      const int base = static_cast<int>(mesh_.vertices.size());
      const int count = static_cast<int>(xyz.size() / 3);
      for (int i = 0; i < count; ++i) {
        mesh_.vertices.push_back(t * Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
      }
      // Polygons as lists of corner indices (into this primitive's positions).
      auto polygon = [&](const TiXmlElement* at, const std::vector<long long>& p, size_t first,
                         size_t corners) {
        std::vector<int> idx;
        for (size_t c = 0; c < corners; ++c) {
          const size_t k = (first + c) * static_cast<size_t>(stride) + vertex_offset;
          if (k >= p.size()) fail(at, "<p> ends before its primitives do");
          if (p[k] >= count) {
            fail(at, "vertex index " + std::to_string(p[k]) + " out of range (" +
                         std::to_string(count) + " positions)");
          }
          idx.push_back(base + static_cast<int>(p[k]));
        }
        for (size_t c = 1; c + 1 < idx.size(); ++c) {
          if (mesh_.triangles.size() >= kMaxMeshTriangles) {
            fail(at, "more than " + std::to_string(kMaxMeshTriangles) +
                         " triangles; decimate the mesh for collisions");
          }
          mesh_.triangles.push_back({idx[0], idx[c], idx[c + 1]});
        }
      };
      if (kind == "polygons") {
        for (const TiXmlElement* pe = prim->FirstChildElement("p"); pe;
             pe = pe->NextSiblingElement("p")) {
          const auto p = integers(pe);
          polygon(pe, p, 0, p.size() / static_cast<size_t>(stride));
        }
        continue;
      }
      const TiXmlElement* pe = prim->FirstChildElement("p");
      if (!pe) continue;  // an empty primitive
      const auto p = integers(pe);
      if (kind == "triangles") {
        const size_t corners = p.size() / static_cast<size_t>(stride);
        if (corners % 3 != 0) fail(pe, "<p> of <triangles> is not a whole number of triangles");
        for (size_t c = 0; c < corners; c += 3) polygon(pe, p, c, 3);
      } else {
        const TiXmlElement* vc = prim->FirstChildElement("vcount");
        if (!vc) fail(prim, "<polylist> has no <vcount>");
        size_t first = 0;
        for (long long n : integers(vc)) {
          if (n < 3) fail(vc, "a polygon needs at least 3 corners");
          polygon(pe, p, first, static_cast<size_t>(n));
          first += static_cast<size_t>(n);
        }
      }
    }
  }

  std::string path_;
  const TiXmlElement* root_;
  TriangleMesh mesh_;
};

}  // namespace

TriangleMesh readColladaMesh(const std::string& path, const std::string& text) {
  checkXmlDepth(text, path, kMaxColladaDepth, "COLLADA meshes need about 10");
  TiXmlDocument doc;
  doc.Parse(text.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    throw InputError(path, doc.ErrorRow(), std::string("invalid COLLADA: ") + doc.ErrorDesc());
  }
  const TiXmlElement* root = doc.RootElement();
  if (!root || root->ValueStr() != "COLLADA") {
    throw InputError(path, root ? root->Row() : 0, "not a COLLADA file (no <COLLADA> root)");
  }
  return Collada(path, root).read();
}

}  // namespace ebba
