#include "mesh/mesh.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/limits.h"
#include "mesh/gltf_loader.h"
#include "mesh/mesh_warning.h"
#include "mesh/obj_loader.h"

namespace prt {

void Bounds::extend(const glm::dvec3& p) {
  lo = glm::min(lo, p);
  hi = glm::max(hi, p);
}

double Bounds::diagonal() const {
  if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) return 0.0;
  return glm::length(hi - lo);
}

Bounds Mesh::bounds() const {
  Bounds b;
  for (const glm::vec3& p : positions) b.extend(glm::dvec3(p));
  return b;
}

void Mesh::append(const Mesh& other) {
  const size_t base = positions.size();
  PRT_ASSERT(base + other.positions.size() <= UINT32_MAX, "mesh exceeds 2^32 vertices");
  // Keep the per-vertex arrays the same length even if a caller filled only positions.
  normals.resize(base, glm::vec3(0, 1, 0));
  vertex_material.resize(base, 0);
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  for (size_t i = 0; i < other.positions.size(); ++i) {
    normals.push_back(i < other.normals.size() ? other.normals[i] : glm::vec3(0, 1, 0));
    vertex_material.push_back(i < other.vertex_material.size() ? other.vertex_material[i] : 0);
  }
  // No reserve of the exact new size: it defeats the vector's geometric growth, and a scene
  // of n objects appended one by one copied its indices n times (1,000 spheres: 55 s).
  for (uint32_t i : other.indices) indices.push_back(i + static_cast<uint32_t>(base));
  if (source.empty()) source = other.source;
}

// Twice the triangle's area vector, in double: float products are exact in double, so the
// result is accurate even for slivers.
static glm::dvec3 area_vector2(const Mesh& m, size_t t) {
  const glm::dvec3 a(m.positions[m.indices[3 * t]]), b(m.positions[m.indices[3 * t + 1]]),
      c(m.positions[m.indices[3 * t + 2]]);
  return glm::cross(b - a, c - a);
}

static bool triangle_in_range(const Mesh& m, size_t t) {
  const size_t n = m.positions.size();
  return m.indices[3 * t] < n && m.indices[3 * t + 1] < n && m.indices[3 * t + 2] < n;
}

size_t compute_area_weighted_normals(Mesh& mesh) {
  std::vector<glm::dvec3> sum(mesh.positions.size(), glm::dvec3(0.0));
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (!triangle_in_range(mesh, t)) continue;  // validate_mesh reports it
    // |cross| = 2·area, so summing the raw cross products weights each face by its area.
    const glm::dvec3 w = area_vector2(mesh, t);
    for (int k = 0; k < 3; ++k) sum[mesh.indices[3 * t + k]] += w;
  }
  mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 1, 0));
  size_t fallback = 0;
  for (size_t i = 0; i < sum.size(); ++i) {
    const double len = glm::length(sum[i]);
    if (len > 0.0 && std::isfinite(len)) {
      mesh.normals[i] = glm::vec3(sum[i] / len);
    } else {
      ++fallback;  // no incident triangle, only degenerate ones, or opposite faces cancelling
    }
  }
  return fallback;
}

double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    if (triangle_in_range(mesh, t)) area += 0.5 * glm::length(area_vector2(mesh, t));
  return area;
}

// A unit normal stored as float and normalised in double is within ~1e-7 of length 1; 1e-3
// only lets through vectors that were normalised (a forgotten normalisation is off by far more).
static constexpr double kUnitNormalTolerance = 1e-3;
// A triangle counts as zero-area when 2·area ≤ 1e-12·(longest edge)²: collinear float inputs give
// a cross product of rounding size (≈1e-16 relative), real slivers are many orders larger.
static constexpr double kZeroAreaRelative = 1e-12;

static bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

static std::string vec_str(const glm::vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x, v.y, v.z);
  return buf;
}

MeshStats validate_mesh(const Mesh& mesh) {
  const std::string& file = mesh.source;
  MeshStats st;
  st.vertices = mesh.vertex_count();
  st.triangles = mesh.triangle_count();
  if (mesh.indices.size() % 3 != 0)
    throw InputError(
        file, "indices",
        "index count " + std::to_string(mesh.indices.size()) + " is not a multiple of 3");
  if (mesh.positions.empty()) throw InputError(file, "positions", "mesh has no vertices");
  if (st.triangles == 0) throw InputError(file, "indices", "mesh has no triangles");
  if (mesh.normals.size() != mesh.positions.size())
    throw InputError(file, "normals",
                     std::to_string(mesh.normals.size()) + " normals for " +
                         std::to_string(mesh.positions.size()) + " vertices");
  if (mesh.vertex_material.size() != mesh.positions.size())
    throw InputError(file, "vertex_material",
                     std::to_string(mesh.vertex_material.size()) + " entries for " +
                         std::to_string(mesh.positions.size()) + " vertices");
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    if (!finite3(mesh.positions[i]))
      throw InputError(file, "positions[" + std::to_string(i) + "]",
                       "not finite: " + vec_str(mesh.positions[i]));
    for (int c = 0; c < 3; ++c)  // squared in areas and normals: keep far from float overflow
      if (std::fabs(mesh.positions[i][c]) > kMaxCoordinateMagnitude)
        throw InputError(file, "positions[" + std::to_string(i) + "]",
                         vec_str(mesh.positions[i]) + " exceeds " +
                             format_limit(kMaxCoordinateMagnitude) +
                             " in magnitude (core/limits.h)");
    if (!finite3(mesh.normals[i]))
      throw InputError(file, "normals[" + std::to_string(i) + "]",
                       "not finite: " + vec_str(mesh.normals[i]));
    const double len = glm::length(glm::dvec3(mesh.normals[i]));
    if (std::abs(len - 1.0) > kUnitNormalTolerance)
      throw InputError(file, "normals[" + std::to_string(i) + "]",
                       "not unit length: " + vec_str(mesh.normals[i]));
    st.bounds.extend(glm::dvec3(mesh.positions[i]));
  }
  std::vector<bool> used(mesh.positions.size(), false);
  for (size_t k = 0; k < mesh.indices.size(); ++k) {
    if (mesh.indices[k] >= mesh.positions.size())
      throw InputError(file, "indices[" + std::to_string(k) + "]",
                       "vertex index " + std::to_string(mesh.indices[k]) +
                           " out of range (vertex count " + std::to_string(st.vertices) + ")");
    used[mesh.indices[k]] = true;
  }
  st.unreferenced_vertices = static_cast<size_t>(std::count(used.begin(), used.end(), false));
  for (size_t t = 0; t < st.triangles; ++t) {
    const glm::dvec3 a(mesh.positions[mesh.indices[3 * t]]),
        b(mesh.positions[mesh.indices[3 * t + 1]]), c(mesh.positions[mesh.indices[3 * t + 2]]);
    const double longest2 =
        std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
    if (glm::length(glm::cross(b - a, c - a)) <= kZeroAreaRelative * longest2)
      ++st.zero_area_triangles;
  }
  return st;
}

void emit_mesh_warning(std::vector<std::string>* sink, const std::string& path,
                       const std::string& message) {
  if (sink) {
    sink->push_back(path + ": " + message);
  } else {
    std::fprintf(stderr, "prtlab: warning: %s: %s\n", path.c_str(), message.c_str());
  }
}

void validate_loaded_mesh(const Mesh& mesh, std::vector<std::string>* sink,
                          const std::string& path) {
  const MeshStats st = validate_mesh(mesh);
  // No triangle with area: nothing to draw and no normal to take (every vertex would get the
  // +Y fallback), so the transfer would be that of a flat floor wherever the points lie.
  if (st.triangles > 0 && st.zero_area_triangles == st.triangles)
    throw InputError(path, "indices",
                     "all " + std::to_string(st.triangles) +
                         " triangles have zero area (collinear or repeated corners): the mesh "
                         "has no surface");
  if (st.zero_area_triangles)
    emit_mesh_warning(sink, path,
                      std::to_string(st.zero_area_triangles) + " zero-area triangles (kept)");
}

static std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

Mesh load_mesh(const std::string& path, std::vector<std::string>* warnings) {
  const std::string ext = lower_extension(path);
  if (ext == ".gltf" || ext == ".glb") return load_gltf(path, warnings);
  if (ext == ".obj") return load_obj(path, warnings);
  const std::string shown = ext.empty() ? std::string("(no extension)") : ext;
  throw InputError(path, "",
                   "unsupported mesh format '" + shown + "' (supported: .gltf, .glb, .obj)");
}

}  // namespace prt
