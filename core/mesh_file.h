// Triangle meshes from files, for collision shapes of URDF links (the 3D view reads visual
// meshes through osgDB; the simulation must not depend on it). Formats: STL (binary and ASCII),
// Wavefront OBJ (v and f; polygons as triangle fans), PLY (ASCII and binary little-endian,
// vertex x y z and face vertex_indices) and COLLADA (.dae: the visual scene's geometries, see
// core/collada_mesh.cpp). Every error names the file, and the line where the
// format has lines.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace ebba {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  // indices into vertices, counter-clockwise
  // The axis-aligned box around the vertices (min, max); zero for an empty mesh.
  Eigen::Vector3d boundsMin() const;
  Eigen::Vector3d boundsMax() const;
};

// Reads the mesh of `path` by its extension (.stl, .obj, .ply, .dae, case-insensitive). Throws
// InputError for a file that cannot be read, another format, a malformed file, an index out of
// range, a non-finite coordinate, or a mesh without triangles; at most kMaxMeshTriangles.
TriangleMesh readMeshFile(const std::string& path);

constexpr size_t kMaxMeshTriangles = 2000000;

// A ball of radius r: an octahedron subdivided `levels` times (8 * 4^levels triangles), every
// vertex on the sphere, so that its lowest point is the sphere's. For tests and benchmarks of
// mesh collisions against the sphere they approximate.
TriangleMesh ballMesh(double r, int levels);
// Writes `mesh` as a Wavefront OBJ file; throws InputError if it cannot.
void writeObj(const TriangleMesh& mesh, const std::string& path);

// The COLLADA reader behind readMeshFile (the file's text already read).
TriangleMesh readColladaMesh(const std::string& path, const std::string& text);

// The convex hull of a mesh's vertices as a closed mesh of outward (counter-clockwise)
// triangles, by incremental construction (each vertex outside the hull so far replaces the faces
// it sees by a fan from their horizon). Points within `eps` of a face count as inside. Throws
// InputError (naming `what`) for a mesh whose vertices are all in one plane: it has no volume.
TriangleMesh convexHull(const TriangleMesh& mesh, const std::string& what, double eps = 1e-9);

}  // namespace ebba
