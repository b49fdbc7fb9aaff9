// prtlab/mesh/mesh.h — triangle meshes in world space, the geometry transfer is computed on.
//
// Positions and normals are world space (node transforms applied, normals by the inverse
// transpose and renormalised). Normals are per vertex and always unit length: loaders that
// find none compute area-weighted ones. Indices are uint32 triangles (no 16-bit limit).
// Every vertex carries the index of its material in the scene (0 for a bare mesh).
// Winding: triangles are counter-clockwise seen from the side their normals point to (the glTF
// convention), so cross(p1 − p0, p2 − p0) agrees with the vertex normals on every loader and
// procedural mesh.
//
// Loaders: load_mesh() below dispatches on the extension to mesh/gltf_loader.h and
// mesh/obj_loader.h; procedural shapes are in mesh/procedural_mesh.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace prt {

struct Bounds {
  glm::dvec3 lo{1e300}, hi{-1e300};
  void extend(const glm::dvec3& p);
  double diagonal() const;  ///< |hi − lo|, 0 for an empty box
};

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;         ///< same length as positions, unit
  std::vector<uint32_t> indices;          ///< 3 per triangle
  std::vector<uint32_t> vertex_material;  ///< same length as positions
  std::string source;                     ///< file path or "procedural:<name>"

  size_t vertex_count() const { return positions.size(); }
  size_t triangle_count() const { return indices.size() / 3; }
  Bounds bounds() const;
  /// Append another mesh (indices offset), e.g. to flatten a scene into one mesh.
  void append(const Mesh& other);
};

/// Area-weighted vertex normals (Σ over incident triangles of the unnormalised cross product),
/// normalised; a vertex with no non-degenerate triangle gets (0, 1, 0) and is counted.
/// Returns the number of such vertices.
size_t compute_area_weighted_normals(Mesh& mesh);

/// What `prtlab info` prints, and the checks every loader applies before returning.
struct MeshStats {
  size_t vertices = 0, triangles = 0, zero_area_triangles = 0, unreferenced_vertices = 0;
  Bounds bounds;
};
/// Throws InputError(mesh.source, field, …) for: no triangles, index out of range, NaN/Inf
/// positions or normals, a coordinate beyond kMaxCoordinateMagnitude (core/limits.h), index
/// count not a multiple of 3. Zero-area triangles are counted
/// (they are legal and harmless to transfer) but not errors.
MeshStats validate_mesh(const Mesh& mesh);

/// Σ of triangle areas (double accumulation); out-of-range triangles are skipped.
double surface_area(const Mesh& mesh);

/// Loads a mesh file by extension (case-insensitive): .gltf / .glb (load_gltf) or .obj
/// (load_obj). Anything else: InputError(path, "", "unsupported mesh format ... (supported:
/// .gltf, .glb, .obj)"). The result is validated (validate_mesh) and has source = path.
/// Warnings (skipped primitives, replaced normals, ...) are appended to *warnings when given,
/// else printed to stderr as "prtlab: warning: <path>: ...".
Mesh load_mesh(const std::string& path, std::vector<std::string>* warnings = nullptr);

}  // namespace prt
