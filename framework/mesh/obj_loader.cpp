#include "mesh/obj_loader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <tiny_obj_loader.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/limits.h"
#include "mesh/mesh_warning.h"

namespace prt {

namespace {

/// The whitespace-separated tokens of one line.
std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

/// Calls f(line_number, tokens) for every non-empty, non-comment line. Lines end at "\n", "\r"
/// or "\r\n", as tinyobjloader's safeGetline splits them: a file with classic-Mac "\r" endings
/// is one line to a "\n" split, and its vertices and faces would reach tinyobjloader unchecked.
template <typename F>
void for_each_line(const std::string& text, F&& f) {
  size_t line_no = 0, b = 0;
  while (b <= text.size()) {
    size_t e = text.find_first_of("\r\n", b);
    if (e == std::string::npos) e = text.size();
    ++line_no;
    const std::vector<std::string_view> t = tokens(std::string_view(text).substr(b, e - b));
    if (!t.empty() && t[0][0] != '#') f(line_no, t);
    b = e + (e + 1 < text.size() && text[e] == '\r' && text[e + 1] == '\n' ? 2 : 1);
  }
}

/// Whether tok is a decimal number as tinyobjloader's parser reads it (sign, digits, '.',
/// exponent): strtod also takes hex ("0x10", "0x1p3"), which tinyobjloader reads as 0.
bool is_decimal_token(const std::string& tok) {
  return tok.find_first_not_of("0123456789+-.eE") == std::string::npos;
}

/// One `f` line as the prescan read it: its number, line and corners (positions, 0-based; kept
/// only for polygons of 5 corners or more, the ones ear clipping can fail on).
struct ObjFace {
  size_t face_no, line, corners;
  std::vector<uint32_t> positions;
};

/// What tinyobjloader does not check (it reads `v nan 0 0` as 0, maps an index that overflows
/// an int to some other vertex, and triangulates a polygon in time quadratic in its corners):
/// every v / vn coordinate a finite number (v also within kMaxCoordinateMagnitude), every face
/// index an integer naming an existing element, every polygon within Limit::FaceCorners.
/// Checked on the text before tinyobjloader sees it. Returns the faces (see ObjFace).
std::vector<ObjFace> prescan_obj(const std::string& path, const std::string& text) {
  // tinyobjloader reads a line up to a NUL byte, and "v 1 2\0 3" as (1, 2, 0): no OBJ has one.
  if (const size_t nul = text.find('\0'); nul != std::string::npos)
    throw InputError(path, "",
                     "line " +
                         std::to_string(1 + std::count(text.begin(), text.begin() + nul, '\n')) +
                         ": a NUL byte (binary data, not OBJ text)");
  std::vector<ObjFace> faces;
  size_t total[3] = {0, 0, 0};  // v, vt, vn in the whole file
  for_each_line(text, [&](size_t, const std::vector<std::string_view>& t) {
    if (t[0] == "v")
      ++total[0];
    else if (t[0] == "vt")
      ++total[1];
    else if (t[0] == "vn")
      ++total[2];
  });
  const uint64_t max_corners = limit_value(Limit::FaceCorners);
  size_t seen[3] = {0, 0, 0}, face_no = 0;
  auto at = [](size_t line) { return "line " + std::to_string(line) + ": "; };
  // A token as quoted in a message: a 1 MB "number" is not echoed whole to the terminal.
  auto quoted = [](const std::string& tok) {
    return tok.size() <= 40
               ? tok
               : tok.substr(0, 32) + "… (" + std::to_string(tok.size()) + " characters)";
  };
  for_each_line(text, [&](size_t line, const std::vector<std::string_view>& t) {
    const bool is_v = t[0] == "v", is_vn = t[0] == "vn";
    if (is_v || is_vn) {
      const std::string field = std::string(t[0]) + " " + std::to_string(++seen[is_v ? 0 : 2]);
      if (t.size() < 4) throw InputError(path, field, at(line) + "expected 3 coordinates");
      for (size_t k = 1; k <= 3; ++k) {
        const std::string tok(t[k]);
        char* end = nullptr;
        const double x = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0' || !std::isfinite(x) || !is_decimal_token(tok))
          throw InputError(path, field,
                           at(line) + "coordinate '" + quoted(tok) + "' is not a finite number");
        if (is_v && std::fabs(x) > kMaxCoordinateMagnitude)
          throw InputError(path, field,
                           at(line) + "coordinate " + quoted(tok) + " exceeds " +
                               format_limit(kMaxCoordinateMagnitude) +
                               " in magnitude (core/limits.h)");
      }
      return;
    }
    if (t[0] == "vt") {
      ++seen[1];
      return;
    }
    if (t[0] != "f") return;
    const std::string field = "face " + std::to_string(++face_no);
    faces.push_back({face_no, line, t.size() - 1, {}});
    if (t.size() - 1 > max_corners)
      throw InputError(path, field,
                       at(line) + "polygon with " + std::to_string(t.size() - 1) + " corners; " +
                           limit_note(Limit::FaceCorners));
    static const char* kinds[3] = {"position", "texture", "normal"};
    for (size_t k = 1; k < t.size(); ++k) {
      std::string_view corner = t[k];
      for (int part = 0; part < 3 && !corner.empty(); ++part) {
        const size_t slash = corner.find('/');
        const std::string num(corner.substr(0, slash));
        corner = slash == std::string_view::npos ? std::string_view() : corner.substr(slash + 1);
        if (num.empty() && part > 0) continue;  // "1//3": no texture index
        char* end = nullptr;
        errno = 0;
        const long long i = std::strtoll(num.c_str(), &end, 10);
        const size_t n = total[part], before = seen[part];
        // Positive indices count from the file's first element, negative ones back from the
        // last element defined so far [OBJ spec, "Referencing vertex data"].
        const bool ok = end != num.c_str() && *end == '\0' && errno == 0 && i != 0 &&
                        (i > 0 ? uint64_t(i) <= n : uint64_t(-(i + 1)) < before);
        if (!ok)
          throw InputError(path, field,
                           at(line) + kinds[part] + " index '" + quoted(num) +
                               "' out of range (the file has " + std::to_string(n) + " " +
                               (part == 0   ? "v"
                                : part == 1 ? "vt"
                                            : "vn") +
                               (i < 0 ? ", " + std::to_string(before) + " before this face" : "") +
                               ")");
        if (part == 0 && t.size() - 1 >= 5)
          faces.back().positions.push_back(uint32_t(i > 0 ? i - 1 : int64_t(before) + i));
      }
    }
  });
  return faces;
}

/// tinyobjloader's ear clipping gives up on a polygon it cannot cut (non-planar, or
/// self-intersecting where it projects it) and drops the rest of it without a word: a polygon
/// of k corners must come back as k − 2 triangles of its own corners, in file order.
void check_triangulation(const std::string& path, const std::vector<ObjFace>& faces,
                         const std::vector<tinyobj::index_t>& corners) {
  const size_t triangles = corners.size() / 3;
  size_t t = 0;
  for (const ObjFace& f : faces) {
    if (f.corners < 3) continue;
    const size_t want = f.corners - 2;
    if (f.corners <= 4) {  // a triangle, or a quad split along a diagonal: never dropped
      t += want;
      continue;
    }
    std::vector<uint32_t> sorted = f.positions;
    std::sort(sorted.begin(), sorted.end());
    auto own = [&](int v) { return std::binary_search(sorted.begin(), sorted.end(), uint32_t(v)); };
    size_t got = 0;
    while (got < want && t < triangles && own(corners[3 * t].vertex_index) &&
           own(corners[3 * t + 1].vertex_index) && own(corners[3 * t + 2].vertex_index)) {
      ++got;
      ++t;
    }
    if (got < want)
      throw InputError(path, "face " + std::to_string(f.face_no),
                       "line " + std::to_string(f.line) + ": the polygon of " +
                           std::to_string(f.corners) + " corners triangulates into " +
                           std::to_string(got) + " triangles, not " + std::to_string(want) +
                           " (non-planar or self-intersecting: part of it would be lost); "
                           "triangulate it in the exporter");
  }
}

std::string trim_lines(const std::string& s) {
  std::string out = s;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r' || out.back() == ' '))
    out.pop_back();
  return out;
}
}  // namespace

Mesh load_obj(const std::string& path, std::vector<std::string>* warnings) {
  const std::string text = read_file(path);  // InputError if missing, unreadable or not a file
  const std::vector<ObjFace> faces = prescan_obj(path, text);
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
    throw InputError(
        path, "",
        "tinyobjloader: " + trim_lines(reader.Error().empty() ? "parse failed" : reader.Error()));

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
  check_triangulation(path, faces, corners);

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
      emit_mesh_warning(
          warnings, path,
          std::to_string(fallback) + " vertices touch only zero-area triangles; normal set to +Y");
  }
  mesh.vertex_material.assign(mesh.positions.size(), 0);
  validate_loaded_mesh(mesh, warnings, path);
  return mesh;
}

}  // namespace prt
