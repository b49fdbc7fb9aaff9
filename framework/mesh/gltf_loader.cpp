// glTF 2.0 → Mesh. See gltf_loader.h for what is read and the error fields.
//
// Long on purpose: one reader (GltfReader) whose steps below share the parsed model and the
// loaded buffers; read_primitive (accessors, strides, normalised integers, bounds checks) is
// most of it, and splitting it would pass that state through a second header.
//
// Order of work: (1) read the bytes, split a GLB into its JSON and BIN chunks with our own
// bounds checks, (2) a pre-pass over the JSON with nlohmann for the errors tinygltf reports
// poorly (bad JSON, unsupported required extensions, missing external buffers), (3) tinygltf
// parses the model and loads the buffers, (4) we walk the node tree and read every accessor
// ourselves, checking each byte range against the loaded buffer.
#include "mesh/gltf_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_parse.h"
#include "core/limits.h"
#include "mesh/gltf_accessor.h"
#include "mesh/gltf_uri.h"
#include "mesh/mesh_warning.h"

namespace prt {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kGlbChunkBin = 0x004E4942;   // "BIN\0"

using gltf::AccessorRule;
std::string idx(const char* what, size_t i) { return gltf::index_path(what, i); }

uint32_t read_u32le(const std::string& b, size_t off) {
  const auto* p = reinterpret_cast<const unsigned char*>(b.data() + off);
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

/// The JSON chunk of a GLB [glTF §4.4], after checking the header and every chunk length against
/// the file size (tinygltf 2.7 trusts the header's total length).
std::string glb_json_chunk(const std::string& path, const std::string& bytes,
                           std::vector<std::string>* warnings) {
  if (bytes.size() < 12)
    throw InputError(
        path, "",
        "truncated GLB: " + std::to_string(bytes.size()) + " bytes, the header alone is 12");
  if (read_u32le(bytes, 0) != kGlbMagic) throw InputError(path, "", "not a GLB file (bad magic)");
  const uint32_t version = read_u32le(bytes, 4), length = read_u32le(bytes, 8);
  if (version != 2)
    throw InputError(path, "", "GLB version " + std::to_string(version) + " (only 2 is supported)");
  if (length > bytes.size())
    throw InputError(path, "",
                     "truncated GLB: header declares " + std::to_string(length) +
                         " bytes, file has " + std::to_string(bytes.size()));
  if (length < bytes.size())
    emit_mesh_warning(warnings, path,
                      std::to_string(bytes.size() - length) + " bytes after the GLB's end ignored");
  std::string json;
  size_t off = 12;
  for (int chunk = 0; off < length; ++chunk) {
    if (length - off < 8)
      throw InputError(path, "", "truncated GLB: chunk " + std::to_string(chunk) + " header");
    const uint32_t clen = read_u32le(bytes, off), ctype = read_u32le(bytes, off + 4);
    if (clen > length - off - 8)
      throw InputError(path, "",
                       "truncated GLB: chunk " + std::to_string(chunk) + " declares " +
                           std::to_string(clen) + " bytes, " + std::to_string(length - off - 8) +
                           " remain");
    if (chunk == 0) {
      if (ctype != kGlbChunkJson) throw InputError(path, "", "GLB: first chunk is not JSON");
      json.assign(bytes, off + 8, clen);
    } else if (chunk == 1 && ctype != kGlbChunkBin) {
      emit_mesh_warning(warnings, path, "GLB: second chunk is not BIN; ignored");
    }
    off += 8 + size_t(clen);
  }
  if (json.empty()) throw InputError(path, "", "GLB has no JSON chunk");
  return json;
}

std::string format_weight(double w) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", w);
  return buf;
}

std::string percent_decode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

/// Checks tinygltf reports poorly or not at all: JSON syntax, required extensions we cannot
/// honour, buffers whose external file is missing or too short.
void precheck_json(const std::string& path, const std::string& json_text, bool binary,
                   const std::string& base_dir, std::vector<std::string>* warnings) {
  // Depth first (tinygltf's recursive parser overflows the stack near 20,000 levels), then
  // syntax and number range, with positions (core/json_parse.h).
  const nlohmann::json j = parse_json(json_text, path);
  if (!j.is_object()) throw InputError(path, "", "glTF JSON must be an object");
  if (j.contains("extensionsRequired") && j["extensionsRequired"].is_array()) {
    for (const auto& e : j["extensionsRequired"]) {
      if (!e.is_string()) continue;
      const std::string name = e.get<std::string>();
      if (name == "KHR_draco_mesh_compression" || name == "EXT_meshopt_compression" ||
          name == "KHR_meshopt_compression" || name == "EXT_mesh_gpu_instancing")
        throw InputError(path, "extensionsRequired",
                         name +
                             " is not supported by this build (re-export the file without it, "
                             "e.g. gltf-transform copy --no-compression)");
      if (name != "KHR_mesh_quantization")
        emit_mesh_warning(warnings, path,
                          "required extension " + name + " ignored (it does not change geometry)");
    }
  }
  if (!j.contains("buffers") || !j["buffers"].is_array()) return;
  const auto& buffers = j["buffers"];
  for (size_t i = 0; i < buffers.size(); ++i) {
    const auto& b = buffers[i];
    if (!b.is_object()) throw InputError(path, idx("buffers", i), "must be an object");
    if (!b.contains("uri")) {
      if (binary && i == 0) continue;  // the GLB's BIN chunk
      throw InputError(path, idx("buffers", i) + ".uri",
                       "missing (only a .glb's first buffer may omit it)");
    }
    if (!b["uri"].is_string())
      throw InputError(path, idx("buffers", i) + ".uri", "must be a string");
    const std::string uri = b["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) {
      const int64_t length = b.contains("byteLength") && b["byteLength"].is_number_unsigned() &&
                                     b["byteLength"].get<uint64_t>() <= uint64_t(INT64_MAX)
                                 ? int64_t(b["byteLength"].get<uint64_t>())
                                 : -1;
      gltf::check_data_uri(path, idx("buffers", i) + ".uri", uri, length);
      continue;
    }
    const std::filesystem::path file = std::filesystem::path(base_dir) / percent_decode(uri);
    std::error_code ec;
    const auto st = std::filesystem::status(file, ec);  // follows symlinks
    if (!std::filesystem::exists(st))
      throw InputError(path, idx("buffers", i) + ".uri",
                       "buffer file not found: '" + uri + "' (looked for " + file.string() + ")");
    if (!std::filesystem::is_regular_file(st))
      throw InputError(path, idx("buffers", i) + ".uri",
                       "'" + uri + "' (" + file.string() + ") is not a regular file");
    const auto size = std::filesystem::file_size(file, ec);
    if (!ec && b.contains("byteLength") && b["byteLength"].is_number_unsigned() &&
        size < b["byteLength"].get<uint64_t>())
      throw InputError(path, idx("buffers", i),
                       "'" + uri + "' has " + std::to_string(size) + " bytes, byteLength says " +
                           std::to_string(b["byteLength"].get<uint64_t>()));
  }
}

// tinygltf's file access, routed through core/file_io.h: only regular files are read (a FIFO
// named by a buffer or image uri must not block), and paths are taken literally (tinygltf's
// default ExpandFilePath runs wordexp(3) on them).
bool fs_exists(const std::string& p, void*) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}
std::string fs_expand(const std::string& p, void*) { return p; }
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& p, void*) {
  try {
    const std::string bytes = read_file(p);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const InputError& e) {
    if (err) *err += std::string(e.what()) + "\n";
    return false;
  }
}
bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "prtlab never writes glTF files\n";
  return false;
}

// Textures are not needed; skip decoding (and a missing image file is then harmless).
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

class GltfReader {
 public:
  GltfReader(const std::string& path, tinygltf::Model& model, uint64_t file_bytes,
             std::vector<std::string>* warnings)
      : path_(path),
        model_(model),
        accessors_(path, model, file_bytes),
        warnings_(warnings),
        max_vertices_(limit_value(Limit::MeshVertices)) {}

  Mesh read_scene();

 private:
  std::vector<double> read_accessor(int index, const std::string& usage, const AccessorRule& rule,
                                    size_t* count_out) const {
    return accessors_.read(index, usage, rule, count_out);
  }
  void read_primitive(int mesh_index, int prim_index, const glm::dmat4& world, Mesh& out);
  void add_mesh(int mesh_index, const glm::dmat4& world, int node_index, Mesh& out);
  void check_instanced_size(const std::vector<int>& roots) const;
  uint64_t declared_count(int accessor) const {
    return accessor >= 0 && size_t(accessor) < model_.accessors.size()
               ? uint64_t(model_.accessors[accessor].count)
               : 0;
  }
  glm::dmat4 local_matrix(int node_index) const;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(path_, field, what);
  }
  void warn(const std::string& msg) const { emit_mesh_warning(warnings_, path_, msg); }

  const std::string& path_;
  tinygltf::Model& model_;
  gltf::AccessorReader accessors_;
  std::vector<std::string>* warnings_;
  uint64_t max_vertices_;  ///< core/limits.h Limit::MeshVertices
};

glm::dmat4 GltfReader::local_matrix(int n) const {
  const tinygltf::Node& node = model_.nodes[n];
  const std::string f = idx("nodes", n);
  auto check = [&](const std::vector<double>& v, size_t len, const char* name) {
    if (!v.empty() && v.size() != len)
      fail(f + "." + name,
           "must have " + std::to_string(len) + " numbers, got " + std::to_string(v.size()));
    for (double x : v)
      if (!std::isfinite(x)) fail(f + "." + name, "not finite");
  };
  check(node.matrix, 16, "matrix");
  check(node.translation, 3, "translation");
  check(node.rotation, 4, "rotation");
  check(node.scale, 3, "scale");
  if (!node.matrix.empty()) {
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[4 * size_t(c) + size_t(r)];  // column-major
    // [glTF §3.7.2.1]: decomposable to T · R · S, so the bottom row is (0, 0, 0, 1); a matrix
    // written row-major has its translation there, and x, y, z of M·p would drop it.
    constexpr double kRowTol = 1e-6;
    if (std::abs(m[0][3]) > kRowTol || std::abs(m[1][3]) > kRowTol || std::abs(m[2][3]) > kRowTol ||
        std::abs(m[3][3] - 1.0) > kRowTol) {
      char row[160];
      std::snprintf(row, sizeof row, "(%g, %g, %g, %g)", m[0][3], m[1][3], m[2][3], m[3][3]);
      fail(f + ".matrix", std::string("the bottom row must be (0, 0, 0, 1), got ") + row +
                              " (glTF matrices are column-major: written row-major?)");
    }
    return m;
  }
  glm::dmat4 t(1.0), r(1.0), s(1.0);
  if (!node.translation.empty())
    t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
  if (!node.rotation.empty()) {
    // glTF stores (x, y, z, w); glm::dquat's constructor takes (w, x, y, z).
    glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    // Scaled by the largest component first: |q|² of (1e200, 0, 0, 1e200) overflows (q / Inf
    // = 0, and mat4_cast(0) is the identity) and that of 1e-200 components underflows to 0.
    const double big = std::max({std::abs(q.w), std::abs(q.x), std::abs(q.y), std::abs(q.z)});
    if (!(big > 0.0)) fail(f + ".rotation", "zero quaternion");
    q = q / big;
    r = glm::mat4_cast(q / glm::length(q));
  }
  if (!node.scale.empty()) {
    s[0][0] = node.scale[0];
    s[1][1] = node.scale[1];
    s[2][2] = node.scale[2];
  }
  return t * r * s;  // [glTF §3.7.2.1]: T · R · S
}

void GltfReader::read_primitive(int mi, int pi, const glm::dmat4& world, Mesh& out) {
  const tinygltf::Primitive& p = model_.meshes[mi].primitives[pi];
  const std::string base = idx("meshes", mi) + "." + idx("primitives", pi);
  if (p.mode != TINYGLTF_MODE_TRIANGLES) {
    warn(base + ": mode " + std::to_string(p.mode) + " is not TRIANGLES (4); primitive skipped");
    return;
  }
  auto pos_it = p.attributes.find("POSITION");
  if (pos_it == p.attributes.end()) fail(base + ".attributes", "no POSITION attribute");
  if (p.extensions.count("KHR_draco_mesh_compression") && pos_it->second >= 0 &&
      size_t(pos_it->second) < model_.accessors.size() &&
      model_.accessors[pos_it->second].bufferView < 0 &&
      !model_.accessors[pos_it->second].sparse.isSparse)
    fail(base + ".extensions", "KHR_draco_mesh_compression is not supported by this build");

  using C = std::vector<int>;
  const AccessorRule pos_rule{
      TINYGLTF_TYPE_VEC3,
      C{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
        TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
        TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
      true, true};
  const AccessorRule nrm_rule{
      TINYGLTF_TYPE_VEC3,
      C{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT},
      false, true};
  const AccessorRule idx_rule{
      TINYGLTF_TYPE_SCALAR,
      C{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
        TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
      true, false};

  const std::string pos_usage = base + ".attributes.POSITION";
  size_t nv = 0;
  const std::vector<double> pos = read_accessor(pos_it->second, pos_usage, pos_rule, &nv);
  for (size_t i = 0; i < pos.size(); ++i)
    if (!std::isfinite(pos[i]))
      fail(idx("accessors", pos_it->second),
           "element " + std::to_string(i / 3) + " is not finite (used as " + pos_usage + ")");
  if (nv > UINT32_MAX) fail(pos_usage, "more than 2^32 vertices");

  Mesh prim;
  prim.source = path_;
  prim.positions.resize(nv);
  for (size_t i = 0; i < nv; ++i)
    prim.positions[i] = glm::vec3(float(pos[3 * i]), float(pos[3 * i + 1]), float(pos[3 * i + 2]));

  if (p.indices >= 0) {
    size_t ni = 0;
    const std::string usage = base + ".indices";
    const std::vector<double> ind = read_accessor(p.indices, usage, idx_rule, &ni);
    if (ni % 3 != 0) fail(usage, "index count " + std::to_string(ni) + " is not a multiple of 3");
    prim.indices.resize(ni);
    for (size_t k = 0; k < ni; ++k) {
      if (ind[k] >= double(nv))
        fail(usage, "index " + std::to_string(uint64_t(ind[k])) + " at position " +
                        std::to_string(k) + " out of range (vertex count " + std::to_string(nv) +
                        ")");
      prim.indices[k] = uint32_t(ind[k]);
    }
  } else {
    if (nv % 3 != 0)
      fail(pos_usage,
           "non-indexed primitive with " + std::to_string(nv) + " vertices (not a multiple of 3)");
    prim.indices.resize(nv);
    for (size_t k = 0; k < nv; ++k) prim.indices[k] = uint32_t(k);
  }
  if (prim.indices.empty()) {
    warn(base + ": no triangles; primitive skipped");
    return;
  }

  // Normals in object space: from the file, or area-weighted (also the fallback per vertex).
  Mesh computed = prim;
  compute_area_weighted_normals(computed);
  auto nrm_it = p.attributes.find("NORMAL");
  if (nrm_it == p.attributes.end()) {
    prim.normals = computed.normals;
  } else {
    size_t nn = 0;
    const std::string usage = base + ".attributes.NORMAL";
    const std::vector<double> nrm = read_accessor(nrm_it->second, usage, nrm_rule, &nn);
    if (nn != nv)
      fail(usage, std::to_string(nn) + " normals for " + std::to_string(nv) + " positions");
    prim.normals.resize(nv);
    size_t replaced = 0;
    for (size_t i = 0; i < nv; ++i) {
      const glm::dvec3 n(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
      const double len = glm::length(n);
      if (!std::isfinite(len))
        fail(idx("accessors", nrm_it->second),
             "element " + std::to_string(i) + " is not finite (used as " + usage + ")");
      if (len > 0.0) {
        prim.normals[i] = glm::vec3(n / len);
      } else {
        prim.normals[i] = computed.normals[i];
        ++replaced;
      }
    }
    if (replaced)
      warn(usage + ": " + std::to_string(replaced) +
           " zero-length normals replaced by area-weighted ones");
  }

  // To world space: positions by W, normals by (W₃ₓ₃⁻¹)ᵀ, renormalised.
  const glm::dmat3 w3(world);
  const double det = glm::determinant(w3);
  const glm::dmat3 nmat = glm::inverseTranspose(w3);
  for (size_t i = 0; i < nv; ++i) {
    const glm::dvec3 wp = glm::dvec3(world * glm::dvec4(glm::dvec3(prim.positions[i]), 1.0));
    prim.positions[i] = glm::vec3(wp);
    if (!std::isfinite(prim.positions[i].x) || !std::isfinite(prim.positions[i].y) ||
        !std::isfinite(prim.positions[i].z))
      fail(pos_usage, "vertex " + std::to_string(i) + " is not finite after the node transform");
    const glm::dvec3 wn = nmat * glm::dvec3(prim.normals[i]);
    const double len = glm::length(wn);
    prim.normals[i] = len > 0.0 && std::isfinite(len) ? glm::vec3(wn / len) : glm::vec3(0, 1, 0);
  }
  if (det < 0.0)  // a mirror turns counter-clockwise triangles clockwise [glTF §3.7.2.1]
    for (size_t t = 0; t + 2 < prim.indices.size(); t += 3)
      std::swap(prim.indices[t + 1], prim.indices[t + 2]);
  prim.vertex_material.assign(nv, 0);
  out.append(prim);
}

void GltfReader::add_mesh(int mi, const glm::dmat4& world, int node_index, Mesh& out) {
  const glm::dmat3 w3(world);
  const double det = glm::determinant(w3);
  if (!(std::abs(det) > 0.0) || !std::isfinite(det)) {
    warn((node_index >= 0 ? idx("nodes", node_index) : std::string("meshes")) +
         ": world transform is singular (zero scale?); " + idx("meshes", mi) + " skipped");
    return;
  }
  // Morph targets are not applied: with a non-zero weight (the node's, else the mesh's) the
  // shape in the file is not the one its base POSITION describes [glTF §3.7.2.2].
  const tinygltf::Mesh& mesh = model_.meshes[mi];
  const std::vector<double>& weights = node_index >= 0 && !model_.nodes[node_index].weights.empty()
                                           ? model_.nodes[node_index].weights
                                           : mesh.weights;
  for (size_t k = 0; k < weights.size(); ++k)
    if (weights[k] != 0.0)
      for (const tinygltf::Primitive& p : mesh.primitives)
        if (k < p.targets.size())
          fail((node_index >= 0 && !model_.nodes[node_index].weights.empty()
                    ? idx("nodes", node_index)
                    : idx("meshes", mi)) +
                   ".weights",
               "morph target " + std::to_string(k) + " has weight " + format_weight(weights[k]) +
                   ", and prtlab does not apply morph targets: bake them into the mesh in the "
                   "exporter");
  for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) read_primitive(mi, int(pi), world, out);
}

// Before any accessor is read: the vertices and triangles of every instance, from the declared
// counts, against Limit::MeshVertices (triangles against twice it: a closed mesh has about two
// per vertex). One mesh instanced by 20,000 nodes is read 20,000 times, so the limit is on the
// total; without this pass a small file could fill memory before the limit is reached.
void GltfReader::check_instanced_size(const std::vector<int>& roots) const {
  uint64_t vertices = 0, triangles = 0, instances = 0;
  auto add = [&](int mi) {
    if (mi < 0 || size_t(mi) >= model_.meshes.size()) return;  // reported by the main pass
    ++instances;
    for (const tinygltf::Primitive& p : model_.meshes[mi].primitives) {
      if (p.mode != TINYGLTF_MODE_TRIANGLES) continue;
      auto pos = p.attributes.find("POSITION");
      const uint64_t nv = pos == p.attributes.end() ? 0 : declared_count(pos->second);
      vertices += nv;
      triangles += (p.indices >= 0 ? declared_count(p.indices) : nv) / 3;
    }
  };
  const size_t nn = model_.nodes.size();
  if (nn == 0)
    for (size_t mi = 0; mi < model_.meshes.size(); ++mi) add(int(mi));
  std::vector<bool> visited(nn, false);
  std::vector<int> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (n < 0 || size_t(n) >= nn || visited[n]) continue;  // reported by the main pass
    visited[n] = true;
    add(model_.nodes[n].mesh);
    for (int c : model_.nodes[n].children) stack.push_back(c);
  }
  if (vertices > max_vertices_ || triangles > 2 * max_vertices_)
    fail("nodes", std::to_string(instances) + " mesh instances hold " + std::to_string(vertices) +
                      " vertices and " + std::to_string(triangles) +
                      " triangles in all (each instance counts); " +
                      limit_note(Limit::MeshVertices) + " (triangles: twice it)");
}

Mesh GltfReader::read_scene() {
  Mesh out;
  out.source = path_;
  const size_t nn = model_.nodes.size();
  std::vector<int> roots;
  if (model_.defaultScene >= 0) {
    if (size_t(model_.defaultScene) >= model_.scenes.size())
      fail("scene", "scene " + std::to_string(model_.defaultScene) + " out of range (file has " +
                        std::to_string(model_.scenes.size()) + ")");
    roots = model_.scenes[model_.defaultScene].nodes;
    for (size_t k = 0; k < roots.size(); ++k)
      if (roots[k] < 0 || size_t(roots[k]) >= nn)
        fail(idx("scenes", model_.defaultScene) + "." + idx("nodes", k),
             "node " + std::to_string(roots[k]) + " out of range (file has " + std::to_string(nn) +
                 ")");
  } else {
    std::vector<bool> is_child(nn, false);
    for (size_t n = 0; n < nn; ++n)
      for (size_t k = 0; k < model_.nodes[n].children.size(); ++k) {
        const int c = model_.nodes[n].children[k];
        if (c < 0 || size_t(c) >= nn)
          fail(idx("nodes", n) + "." + idx("children", k),
               "node " + std::to_string(c) + " out of range (file has " + std::to_string(nn) + ")");
        is_child[c] = true;
      }
    for (size_t n = 0; n < nn; ++n)
      if (!is_child[n]) roots.push_back(int(n));
    if (model_.scenes.size() > 1)
      warn("no default scene among " + std::to_string(model_.scenes.size()) +
           " scenes; loading all root nodes");
  }
  check_instanced_size(roots);
  if (nn == 0 && !model_.meshes.empty()) {
    warn("no nodes; each mesh loaded once, untransformed");
    for (size_t mi = 0; mi < model_.meshes.size(); ++mi)
      add_mesh(int(mi), glm::dmat4(1.0), -1, out);
  }
  // Depth-first over the node forest with an explicit stack (no recursion depth limit);
  // a node reached twice means the hierarchy is not a set of trees (or has a cycle).
  std::vector<bool> visited(nn, false);
  std::vector<std::pair<int, glm::dmat4>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, glm::dmat4(1.0));
  while (!stack.empty()) {
    const auto [n, parent] = stack.back();
    stack.pop_back();
    if (visited[n])
      fail(idx("nodes", n), "node reached twice: the node hierarchy must be a set of trees");
    visited[n] = true;
    const tinygltf::Node& node = model_.nodes[n];
    const glm::dmat4 world = parent * local_matrix(n);
    if (node.mesh >= 0) {
      if (size_t(node.mesh) >= model_.meshes.size())
        fail(idx("nodes", n) + ".mesh", "mesh " + std::to_string(node.mesh) +
                                            " out of range (file has " +
                                            std::to_string(model_.meshes.size()) + ")");
      add_mesh(node.mesh, world, n, out);
    }
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) {
      if (*c < 0 || size_t(*c) >= nn)
        fail(idx("nodes", n) + ".children", "node " + std::to_string(*c) + " out of range");
      stack.emplace_back(*c, world);
    }
  }
  if (out.triangle_count() == 0)
    fail("meshes", "empty mesh: no triangles in the " +
                       std::string(model_.defaultScene >= 0 ? "default scene" : "file"));
  return out;
}

}  // namespace

Mesh load_gltf(const std::string& path, std::vector<std::string>* warnings) {
  const std::string bytes = read_file(path);
  const bool binary = bytes.size() >= 4 && read_u32le(bytes, 0) == kGlbMagic;
  const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  if (!binary && (ext == ".glb" || ext == ".GLB")) {
    if (bytes.size() < 12)
      throw InputError(
          path, "",
          "truncated GLB: " + std::to_string(bytes.size()) + " bytes, the header alone is 12");
    throw InputError(path, "", "not a GLB file (bad magic)");
  }
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  const std::string json = binary ? glb_json_chunk(path, bytes, warnings) : bytes;
  precheck_json(path, json, binary, base_dir, warnings);

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{fs_exists, fs_expand, fs_read, fs_write, nullptr});
  std::string err, warn;
  bool ok = false;
  try {
    if (binary) {
      if (bytes.size() > std::numeric_limits<unsigned int>::max())
        throw InputError(path, "", "GLB larger than 4 GiB");
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn,
                                       reinterpret_cast<const unsigned char*>(bytes.data()),
                                       static_cast<unsigned int>(bytes.size()), base_dir);
    } else {
      ok = loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                      static_cast<unsigned int>(bytes.size()), base_dir);
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("tinygltf: ") + e.what());
  }
  auto trim = [](std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
  };
  if (!warn.empty())
    emit_mesh_warning(warnings, path, "tinygltf: " + gltf::shorten_data_uris(trim(warn)));
  if (!ok)
    throw InputError(
        path, "", "tinygltf: " + gltf::shorten_data_uris(trim(err.empty() ? "load failed" : err)));

  uint64_t file_bytes = json.size();
  for (const tinygltf::Buffer& b : model.buffers) file_bytes += b.data.size();
  Mesh mesh = GltfReader(path, model, file_bytes, warnings).read_scene();
  validate_loaded_mesh(mesh, warnings, path);
  return mesh;
}

}  // namespace prt
