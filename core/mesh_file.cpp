#include "core/mesh_file.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "core/input_error.h"
#include "core/number_text.h"
#include "core/text.h"

namespace ebba {

Eigen::Vector3d TriangleMesh::boundsMin() const {
  if (vertices.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d m = vertices[0];
  for (const auto& v : vertices) m = m.cwiseMin(v);
  return m;
}

Eigen::Vector3d TriangleMesh::boundsMax() const {
  if (vertices.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d m = vertices[0];
  for (const auto& v : vertices) m = m.cwiseMax(v);
  return m;
}

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::istringstream in(line);
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

double number(const std::string& path, int line, const std::string& text) {
  const auto v = parseDouble(text);
  if (!v || !std::isfinite(*v)) {
    throw InputError(path, line, "'" + text + "' is not a finite number");
  }
  return *v;
}

void addTriangle(TriangleMesh& m, const std::string& path, int line, int a, int b, int c) {
  const int n = static_cast<int>(m.vertices.size());
  for (int i : {a, b, c}) {
    if (i < 0 || i >= n) {
      throw InputError(path, line,
                       "vertex index " + std::to_string(i) + " out of range (the mesh has " +
                           std::to_string(n) + " vertices before this face)");
    }
  }
  if (m.triangles.size() >= kMaxMeshTriangles) {
    throw InputError(path, line,
                     "more than " + std::to_string(kMaxMeshTriangles) +
                         " triangles; decimate the mesh for collisions");
  }
  m.triangles.push_back({a, b, c});
}

// --- STL -----------------------------------------------------------------------------------

TriangleMesh readStl(const std::string& path, const std::string& bytes) {
  TriangleMesh m;
  // Binary: an 80-byte header, a triangle count, 50 bytes per triangle. A binary file may
  // begin with "solid" too, so the size decides.
  if (bytes.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ull * n) {
      if (n > kMaxMeshTriangles) {
        throw InputError(path, 0,
                         "more than " + std::to_string(kMaxMeshTriangles) +
                             " triangles; decimate the mesh for collisions");
      }
      for (uint32_t t = 0; t < n; ++t) {
        const char* p = bytes.data() + 84 + 50ull * t + 12;  // after the normal
        for (int k = 0; k < 3; ++k) {
          float xyz[3];
          std::memcpy(xyz, p + 12 * k, 12);
          const Eigen::Vector3d v(xyz[0], xyz[1], xyz[2]);
          if (!v.allFinite()) {
            throw InputError(path, 0, "triangle " + std::to_string(t) + ": non-finite vertex");
          }
          m.vertices.push_back(v);
        }
        const int b = static_cast<int>(m.vertices.size()) - 3;
        m.triangles.push_back({b, b + 1, b + 2});
      }
      return m;
    }
  }
  if (bytes.compare(0, 5, "solid") != 0) {
    throw InputError(path, 0,
                     "not an STL file: neither binary (its size does not match the triangle "
                     "count) nor ASCII (no 'solid' at the start)");
  }
  std::istringstream in(bytes);
  int line = 0, in_facet = 0;
  for (std::string text; std::getline(in, text);) {
    ++line;
    const auto w = words(text);
    if (w.empty()) continue;
    if (w[0] == "vertex") {
      if (w.size() != 4) throw InputError(path, line, "'vertex' needs 3 coordinates");
      m.vertices.emplace_back(number(path, line, w[1]), number(path, line, w[2]),
                              number(path, line, w[3]));
      ++in_facet;
    } else if (w[0] == "endloop") {
      if (in_facet != 3) {
        throw InputError(path, line,
                         "a facet needs 3 vertices, this one has " + std::to_string(in_facet));
      }
      const int b = static_cast<int>(m.vertices.size()) - 3;
      addTriangle(m, path, line, b, b + 1, b + 2);
      in_facet = 0;
    }
  }
  return m;
}

// --- OBJ -----------------------------------------------------------------------------------

TriangleMesh readObj(const std::string& path, const std::string& bytes) {
  TriangleMesh m;
  std::istringstream in(bytes);
  int line = 0;
  for (std::string text; std::getline(in, text);) {
    ++line;
    const auto w = words(text);
    if (w.empty() || w[0][0] == '#') continue;
    if (w[0] == "v") {
      if (w.size() < 4) throw InputError(path, line, "'v' needs 3 coordinates");
      m.vertices.emplace_back(number(path, line, w[1]), number(path, line, w[2]),
                              number(path, line, w[3]));
    } else if (w[0] == "f") {
      if (w.size() < 4) throw InputError(path, line, "a face needs at least 3 vertices");
      std::vector<int> idx;
      for (size_t k = 1; k < w.size(); ++k) {
        // v, v/vt, v//vn or v/vt/vn; negative indices count back from the last vertex.
        const auto i = parseInteger(w[k].substr(0, w[k].find('/')));
        if (!i || *i == 0) throw InputError(path, line, "'" + w[k] + "' is not a vertex index");
        const long long n = static_cast<long long>(m.vertices.size());
        idx.push_back(static_cast<int>(*i > 0 ? *i - 1 : n + *i));
      }
      for (size_t k = 1; k + 1 < idx.size(); ++k) {
        addTriangle(m, path, line, idx[0], idx[k], idx[k + 1]);
      }
    }
  }
  return m;
}

// --- PLY -----------------------------------------------------------------------------------

struct PlyProperty {
  std::string name, type, count_type;  // count_type: for lists
  bool list = false;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> props;
};

int plySize(const std::string& path, int line, const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  throw InputError(path, line, "unknown PLY type '" + t + "'");
}

double plyBinary(const char* p, const std::string& t) {
  if (t == "char" || t == "int8") return static_cast<int8_t>(*p);
  if (t == "uchar" || t == "uint8") return static_cast<uint8_t>(*p);
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  if (t == "short" || t == "int16") return get(int16_t{});
  if (t == "ushort" || t == "uint16") return get(uint16_t{});
  if (t == "int" || t == "int32") return get(int32_t{});
  if (t == "uint" || t == "uint32") return get(uint32_t{});
  if (t == "float" || t == "float32") return get(float{});
  return get(double{});
}

TriangleMesh readPly(const std::string& path, const std::string& bytes) {
  if (bytes.compare(0, 3, "ply") != 0) throw InputError(path, 1, "not a PLY file (no 'ply')");
  std::vector<PlyElement> elements;
  std::string format;
  size_t pos = 0;
  int line = 0;
  for (;;) {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) throw InputError(path, line, "the header has no end_header");
    std::string text = bytes.substr(pos, end - pos);
    if (!text.empty() && text.back() == '\r') text.pop_back();
    pos = end + 1;
    ++line;
    const auto w = words(text);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info" || w[0] == "ply") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() < 2) throw InputError(path, line, "'format' needs a format");
      format = w[1];
      if (format != "ascii" && format != "binary_little_endian") {
        throw InputError(path, line,
                         "PLY format '" + format +
                             "' is not supported (ascii, "
                             "binary_little_endian)");
      }
    } else if (w[0] == "element") {
      const auto n = w.size() == 3 ? parseInteger(w[2]) : std::nullopt;
      if (!n || *n < 0) throw InputError(path, line, "'element' needs a name and a count");
      elements.push_back({w[1], *n, {}});
    } else if (w[0] == "property") {
      if (elements.empty()) throw InputError(path, line, "a property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        p.count_type = w[2];
        p.type = w[3];
        p.name = w[4];
        plySize(path, line, p.count_type);
      } else if (w.size() == 3) {
        p.type = w[1];
        p.name = w[2];
      } else {
        throw InputError(path, line, "malformed property");
      }
      plySize(path, line, p.type);
      elements.back().props.push_back(p);
    }
  }
  if (format.empty()) throw InputError(path, line, "the header has no format");
  TriangleMesh m;
  const bool ascii = format == "ascii";
  std::istringstream text_in(ascii ? bytes.substr(pos) : std::string());
  int data_line = line;
  auto nextWords = [&]() {
    for (std::string t; std::getline(text_in, t);) {
      ++data_line;
      auto w = words(t);
      if (!w.empty()) return w;
    }
    throw InputError(path, data_line, "the file ends before its elements do");
  };
  auto need = [&](size_t n) {
    if (pos + n > bytes.size()) throw InputError(path, 0, "the file ends before its elements do");
  };
  for (const PlyElement& e : elements) {
    const bool vertex = e.name == "vertex", face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, ifaces = -1;
    for (size_t k = 0; k < e.props.size(); ++k) {
      if (e.props[k].name == "x") ix = static_cast<int>(k);
      if (e.props[k].name == "y") iy = static_cast<int>(k);
      if (e.props[k].name == "z") iz = static_cast<int>(k);
      if (e.props[k].list &&
          (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index"))
        ifaces = static_cast<int>(k);
    }
    if (vertex && (ix < 0 || iy < 0 || iz < 0)) {
      throw InputError(path, 0, "element 'vertex' needs properties x, y and z");
    }
    if (face && ifaces < 0) {
      throw InputError(path, 0, "element 'face' needs a list property vertex_indices");
    }
    for (long long r = 0; r < e.count; ++r) {
      std::vector<double> scalars(e.props.size(), 0.0);
      std::vector<int> list;
      std::vector<std::string> w;
      size_t wi = 0;
      if (ascii) w = nextWords();
      auto take = [&](const std::string& type) -> double {
        if (ascii) {
          if (wi >= w.size()) throw InputError(path, data_line, "too few values in this row");
          return number(path, data_line, w[wi++]);
        }
        const int s = plySize(path, 0, type);
        need(static_cast<size_t>(s));
        const double v = plyBinary(bytes.data() + pos, type);
        pos += static_cast<size_t>(s);
        return v;
      };
      for (size_t k = 0; k < e.props.size(); ++k) {
        const PlyProperty& p = e.props[k];
        if (!p.list) {
          scalars[k] = take(p.type);
          continue;
        }
        const double n = take(p.count_type);
        if (n < 0 || n > 1000) throw InputError(path, data_line, "a list of " + std::to_string(n));
        for (int j = 0; j < static_cast<int>(n); ++j) {
          const double v = take(p.type);
          if (static_cast<int>(k) == ifaces) list.push_back(static_cast<int>(v));
        }
      }
      if (vertex) {
        const Eigen::Vector3d v(scalars[ix], scalars[iy], scalars[iz]);
        if (!v.allFinite()) throw InputError(path, data_line, "non-finite vertex");
        m.vertices.push_back(v);
      } else if (face) {
        if (list.size() < 3) throw InputError(path, data_line, "a face needs at least 3 vertices");
        for (size_t k = 1; k + 1 < list.size(); ++k) {
          if (m.triangles.size() >= kMaxMeshTriangles) {
            throw InputError(path, data_line,
                             "more than " + std::to_string(kMaxMeshTriangles) +
                                 " triangles; decimate the mesh for collisions");
          }
          m.triangles.push_back({list[0], list[k], list[k + 1]});
        }
      }
    }
  }
  // Faces may come before vertices in a PLY file: check the indices against the final count.
  for (const auto& t : m.triangles) {
    for (int i : t) {
      if (i < 0 || i >= static_cast<int>(m.vertices.size())) {
        throw InputError(path, 0,
                         "vertex index " + std::to_string(i) + " out of range (" +
                             std::to_string(m.vertices.size()) + " vertices)");
      }
    }
  }
  return m;
}

}  // namespace

TriangleMesh convexHull(const TriangleMesh& mesh, const std::string& what, double eps) {
  // Distinct vertices only (STL repeats every vertex per triangle).
  std::vector<Eigen::Vector3d> pts = mesh.vertices;
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  const double scale = std::max(1e-12, (mesh.boundsMax() - mesh.boundsMin()).norm());
  const double tol = eps * scale;
  auto noVolume = [&] {
    return InputError(what +
                      ": the mesh is flat (all its vertices in one plane); its convex "
                      "hull has no volume: use collision_meshes: box or trimesh");
  };
  if (pts.size() < 4) throw noVolume();
  // A first tetrahedron: the extremes in x, the point farthest from their line, then the one
  // farthest from their plane.
  int a = 0, b = 0;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
    if (pts[i].x() < pts[a].x()) a = i;
    if (pts[i].x() > pts[b].x()) b = i;
  }
  if ((pts[b] - pts[a]).norm() <= tol) {  // all at one x: take the farthest pair from pts[0]
    for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
      if ((pts[i] - pts[a]).norm() > (pts[b] - pts[a]).norm()) b = i;
    }
  }
  const Eigen::Vector3d ab = (pts[b] - pts[a]).normalized();
  int c = -1;
  double best = tol;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
    const double d = ab.cross(pts[i] - pts[a]).norm();
    if (d > best) best = d, c = i;
  }
  if (c < 0) throw noVolume();
  const Eigen::Vector3d n0 = (pts[b] - pts[a]).cross(pts[c] - pts[a]).normalized();
  int d = -1;
  best = tol;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
    const double h = std::fabs(n0.dot(pts[i] - pts[a]));
    if (h > best) best = h, d = i;
  }
  if (d < 0) throw noVolume();

  std::vector<std::array<int, 3>> faces;
  auto normal = [&](const std::array<int, 3>& f) {
    return (pts[f[1]] - pts[f[0]]).cross(pts[f[2]] - pts[f[0]]);
  };
  auto above = [&](const std::array<int, 3>& f, const Eigen::Vector3d& p) {
    const Eigen::Vector3d n = normal(f);
    const double len = n.norm();
    return len > 0.0 && n.dot(p - pts[f[0]]) / len > tol;
  };
  // The tetrahedron's faces, each turned to face away from its centroid.
  const Eigen::Vector3d centroid = 0.25 * (pts[a] + pts[b] + pts[c] + pts[d]);
  for (std::array<int, 3> f : {std::array<int, 3>{a, b, c}, {a, b, d}, {b, c, d}, {c, a, d}}) {
    if (normal(f).dot(centroid - pts[f[0]]) > 0.0) std::swap(f[1], f[2]);
    faces.push_back(f);
  }
  std::vector<char> visible;
  std::vector<std::pair<int, int>> edges;
  for (int p = 0; p < static_cast<int>(pts.size()); ++p) {
    if (p == a || p == b || p == c || p == d) continue;
    visible.assign(faces.size(), 0);
    bool any = false;
    for (size_t f = 0; f < faces.size(); ++f) {
      if (above(faces[f], pts[p])) visible[f] = 1, any = true;
    }
    if (!any) continue;  // inside the hull so far
    // The horizon: directed edges of visible faces whose reverse is not on a visible face.
    edges.clear();
    for (size_t f = 0; f < faces.size(); ++f) {
      if (!visible[f]) continue;
      for (int k = 0; k < 3; ++k) edges.emplace_back(faces[f][k], faces[f][(k + 1) % 3]);
    }
    std::sort(edges.begin(), edges.end());
    std::vector<std::array<int, 3>> next;
    for (size_t f = 0; f < faces.size(); ++f) {
      if (!visible[f]) next.push_back(faces[f]);
    }
    for (const auto& [u, v] : edges) {
      if (!std::binary_search(edges.begin(), edges.end(), std::make_pair(v, u))) {
        next.push_back({u, v, p});
      }
    }
    faces.swap(next);
  }
  // Keep only the vertices the faces use, renumbered.
  TriangleMesh hull;
  std::vector<int> index(pts.size(), -1);
  for (auto& f : faces) {
    for (int& i : f) {
      if (index[i] < 0) {
        index[i] = static_cast<int>(hull.vertices.size());
        hull.vertices.push_back(pts[i]);
      }
      i = index[i];
    }
  }
  hull.triangles = std::move(faces);
  return hull;
}

TriangleMesh ballMesh(double r, int levels) {
  TriangleMesh m;
  m.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                 {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return mid[key] = static_cast<int>(m.vertices.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(4 * m.triangles.size());
    for (const auto& t : m.triangles) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles.swap(next);
  }
  for (auto& v : m.vertices) v *= r;
  return m;
}

void writeObj(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  for (const auto& v : mesh.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : mesh.triangles) {
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  if (!out) throw InputError(path, 0, "cannot write the mesh file");
}

TriangleMesh readMeshFile(const std::string& path) {
  const std::string bytes = readWholeFile(path, "mesh file");
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : lower(path.substr(dot + 1));
  TriangleMesh m;
  if (ext == "stl") {
    m = readStl(path, bytes);
  } else if (ext == "obj") {
    m = readObj(path, bytes);
  } else if (ext == "ply") {
    m = readPly(path, bytes);
  } else if (ext == "dae") {
    m = readColladaMesh(path, bytes);
  } else {
    throw InputError(path, 0,
                     "collision meshes are read from STL, OBJ, PLY or COLLADA files, not '." + ext +
                         "' (convert it, e.g. with meshlab or assimp, or give the link a box, "
                         "cylinder, sphere or capsule collision)");
  }
  if (m.triangles.empty()) throw InputError(path, 0, "the mesh has no triangles");
  return m;
}

}  // namespace ebba
