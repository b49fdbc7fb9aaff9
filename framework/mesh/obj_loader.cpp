#include "mesh/obj_loader.h"

#include <tiny_obj_loader.h>

#include <cmath>
#include <sstream>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "mesh/mesh_warning.h"

namespace prt {

namespace {
std::string trim_lines(const std::string& s) {
  std::string out = s;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r' || out.back() == ' '))
    out.pop_back();
  return out;
}
}  // namespace

Mesh load_obj(const std::string& path, std::vector<std::string>* warnings) {
  const std::string text = read_file(path);  // InputError if missing or unreadable
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  // ParseFromString: the .mtl is never opened (materials come from the scene file).
  const bool ok = reader.ParseFromString(text, "", config);
  if (!reader.Warning().empty()) {
    std::istringstream lines(reader.Warning());
    for (std::string line; std::getline(lines, line);)
      if (!line.empty() && line.find("material") == std::string::npos)
        emit_mesh_warning(warnings, path, "tinyobjloader: " + trim_lines(line));
  }
  if (!ok || !reader.Error().empty())
    throw InputError(path, "",
                     "tinyobjloader: " + trim_lines(reader.Error().empty() ? "parse failed"
                                                                           : reader.Error()));

  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const size_t np = attrib.vertices.size() / 3, nn = attrib.normals.size() / 3;
  for (size_t i = 0; i < attrib.vertices.size(); ++i)
    if (!std::isfinite(attrib.vertices[i]))
      throw InputError(path, "v " + std::to_string(i / 3 + 1), "coordinate is not finite");

  // Gather the triangle corners of every shape, checking every index against the arrays.
  std::vector<tinyobj::index_t> corners;
  size_t face_no = 0, skipped = 0;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const tinyobj::mesh_t& m = shape.mesh;
    size_t off = 0;
    for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
      const size_t fv = m.num_face_vertices[f];
      ++face_no;
      if (off + fv > m.indices.size())
        throw InputError(path, "face " + std::to_string(face_no), "face runs past the index list");
      if (fv != 3) {  // triangulation leaves only degenerate faces (< 3 corners) behind
        ++skipped;
        off += fv;
        continue;
      }
      for (size_t k = 0; k < 3; ++k) {
        const tinyobj::index_t c = m.indices[off + k];
        if (c.vertex_index < 0 || size_t(c.vertex_index) >= np)
          throw InputError(path, "face " + std::to_string(face_no),
                           "position index " + std::to_string(c.vertex_index + 1) +
                               " out of range (the file has " + std::to_string(np) + " v)");
        if (c.normal_index >= 0 && size_t(c.normal_index) >= nn)
          throw InputError(path, "face " + std::to_string(face_no),
                           "normal index " + std::to_string(c.normal_index + 1) +
                               " out of range (the file has " + std::to_string(nn) + " vn)");
        corners.push_back(c);
      }
      off += fv;
    }
  }
  if (skipped)
    emit_mesh_warning(warnings, path,
                      std::to_string(skipped) + " faces with fewer than 3 corners skipped");
  if (corners.empty()) throw InputError(path, "f", "empty mesh: the file has no faces");

  // Consistent normals: every corner names one, and each named one is finite and non-zero.
  size_t with_normal = 0;
  bool normals_ok = true;
  for (const tinyobj::index_t& c : corners) {
    if (c.normal_index < 0) continue;
    ++with_normal;
    const double x = attrib.normals[3 * size_t(c.normal_index)],
                 y = attrib.normals[3 * size_t(c.normal_index) + 1],
                 z = attrib.normals[3 * size_t(c.normal_index) + 2];
    const double len = std::sqrt(x * x + y * y + z * z);
    if (!std::isfinite(len) || len == 0.0) normals_ok = false;
  }
  const bool use_file_normals = normals_ok && with_normal == corners.size();
  if (!use_file_normals && with_normal > 0)
    emit_mesh_warning(warnings, path,
                      normals_ok ? std::to_string(corners.size() - with_normal) + " of " +
                                       std::to_string(corners.size()) +
                                       " face corners have no normal; all file normals ignored, "
                                       "area-weighted normals computed"
                                 : "zero-length or non-finite vn; all file normals ignored, "
                                   "area-weighted normals computed");

  // One vertex per distinct (position, normal) pair (normal −1 when computing normals).
  Mesh mesh;
  mesh.source = path;
  std::unordered_map<uint64_t, uint32_t> vertex_of;
  mesh.indices.reserve(corners.size());
  for (const tinyobj::index_t& c : corners) {
    const uint32_t pi = uint32_t(c.vertex_index);
    const uint32_t ni = use_file_normals ? uint32_t(c.normal_index) : UINT32_MAX;
    const uint64_t key = (uint64_t(pi) << 32) | ni;
    auto [it, inserted] = vertex_of.emplace(key, uint32_t(mesh.positions.size()));
    if (inserted) {
      mesh.positions.emplace_back(float(attrib.vertices[3 * size_t(pi)]),
                                  float(attrib.vertices[3 * size_t(pi) + 1]),
                                  float(attrib.vertices[3 * size_t(pi) + 2]));
      if (use_file_normals) {
        const glm::dvec3 n(attrib.normals[3 * size_t(ni)], attrib.normals[3 * size_t(ni) + 1],
                           attrib.normals[3 * size_t(ni) + 2]);
        mesh.normals.emplace_back(glm::vec3(n / glm::length(n)));
      }
    }
    mesh.indices.push_back(it->second);
  }
  if (!use_file_normals) {
    const size_t fallback = compute_area_weighted_normals(mesh);
    if (fallback)
      emit_mesh_warning(warnings, path,
                        std::to_string(fallback) +
                            " vertices touch only zero-area triangles; normal set to +Y");
  }
  mesh.vertex_material.assign(mesh.positions.size(), 0);
  validate_loaded_mesh(mesh, warnings, path);
  return mesh;
}

}  // namespace prt
