// glTF 2.0 → Mesh. See gltf_loader.h for what is read and the error fields.
//
// Order of work: (1) read the bytes, split a GLB into its JSON and BIN chunks with our own
// bounds checks, (2) a pre-pass over the JSON with nlohmann for the errors tinygltf reports
// poorly (bad JSON, unsupported required extensions, missing external buffers), (3) tinygltf
// parses the model and loads the buffers, (4) we walk the node tree and read every accessor
// ourselves, checking each byte range against the loaded buffer.
#include "mesh/gltf_loader.h"

#include <tiny_gltf.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "mesh/mesh_warning.h"

namespace prt {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kGlbChunkBin = 0x004E4942;   // "BIN\0"
constexpr size_t kMaxAccessorCount = size_t(1) << 26;

std::string idx(const char* what, size_t i) { return std::string(what) + "[" + std::to_string(i) + "]"; }

uint32_t read_u32le(const std::string& b, size_t off) {
  const auto* p = reinterpret_cast<const unsigned char*>(b.data() + off);
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

/// The JSON chunk of a GLB [glTF §4.4], after checking the header and every chunk length against
/// the file size (tinygltf 2.7 trusts the header's total length).
std::string glb_json_chunk(const std::string& path, const std::string& bytes,
                           std::vector<std::string>* warnings) {
  if (bytes.size() < 12)
    throw InputError(path, "", "truncated GLB: " + std::to_string(bytes.size()) +
                                   " bytes, the header alone is 12");
  if (read_u32le(bytes, 0) != kGlbMagic) throw InputError(path, "", "not a GLB file (bad magic)");
  const uint32_t version = read_u32le(bytes, 4), length = read_u32le(bytes, 8);
  if (version != 2)
    throw InputError(path, "", "GLB version " + std::to_string(version) + " (only 2 is supported)");
  if (length > bytes.size())
    throw InputError(path, "", "truncated GLB: header declares " + std::to_string(length) +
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
      throw InputError(path, "", "truncated GLB: chunk " + std::to_string(chunk) + " declares " +
                                     std::to_string(clen) + " bytes, " +
                                     std::to_string(length - off - 8) + " remain");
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
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "", std::string("invalid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(path, "", "glTF JSON must be an object");
  if (j.contains("extensionsRequired") && j["extensionsRequired"].is_array()) {
    for (const auto& e : j["extensionsRequired"]) {
      if (!e.is_string()) continue;
      const std::string name = e.get<std::string>();
      if (name == "KHR_draco_mesh_compression" || name == "EXT_meshopt_compression" ||
          name == "KHR_meshopt_compression" || name == "EXT_mesh_gpu_instancing")
        throw InputError(path, "extensionsRequired",
                         name + " is not supported by this build (re-export the file without it, "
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
    if (!b["uri"].is_string()) throw InputError(path, idx("buffers", i) + ".uri", "must be a string");
    const std::string uri = b["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) continue;
    const std::filesystem::path file = std::filesystem::path(base_dir) / percent_decode(uri);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
      throw InputError(path, idx("buffers", i) + ".uri",
                       "buffer file not found: '" + uri + "' (looked for " + file.string() + ")");
    const auto size = std::filesystem::file_size(file, ec);
    if (!ec && b.contains("byteLength") && b["byteLength"].is_number_unsigned() &&
        size < b["byteLength"].get<uint64_t>())
      throw InputError(path, idx("buffers", i),
                       "'" + uri + "' has " + std::to_string(size) + " bytes, byteLength says " +
                           std::to_string(b["byteLength"].get<uint64_t>()));
  }
}

// Textures are not needed; skip decoding (and a missing image file is then harmless).
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

/// Which encodings an accessor may use for one purpose.
struct AccessorRule {
  int type;                       ///< TINYGLTF_TYPE_*
  std::vector<int> components;    ///< allowed TINYGLTF_COMPONENT_TYPE_*
  bool allow_unnormalized_int;    ///< integer values read as-is (indices, [Quant] positions)
  bool allow_normalized_int;      ///< integer values mapped by [glTF §3.11]
};

int component_size(int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;
    default: return 0;
  }
}

const char* component_name(int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "DOUBLE";
    default: return "unknown";
  }
}

int type_components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    default: return "a matrix or unknown type";
  }
}

/// One component at p (memcpy: glTF data need not be aligned in memory), as double.
/// Normalised integers by [glTF §3.11, "Animations", normalised integer table].
double read_component(const unsigned char* p, int ct, bool normalized) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: return 0.0;  // excluded by the rule check
  }
}

class GltfReader {
 public:
  GltfReader(const std::string& path, tinygltf::Model& model, std::vector<std::string>* warnings)
      : path_(path), model_(model), warnings_(warnings) {}

  Mesh read_scene();

 private:
  /// Reads accessor `index`, referenced from `usage`, as count × components doubles.
  std::vector<double> read_accessor(int index, const std::string& usage, const AccessorRule& rule,
                                    size_t* count_out);
  /// Byte pointer to [offset, offset + need) of bufferView `bv_index`, after checking the view
  /// against its buffer and the range against the view.
  const unsigned char* view_range(int bv_index, uint64_t offset, uint64_t need,
                                  const std::string& field, const std::string& what);
  void read_primitive(int mesh_index, int prim_index, const glm::dmat4& world, Mesh& out);
  void add_mesh(int mesh_index, const glm::dmat4& world, int node_index, Mesh& out);
  glm::dmat4 local_matrix(int node_index) const;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(path_, field, what);
  }
  void warn(const std::string& msg) const { emit_mesh_warning(warnings_, path_, msg); }

  const std::string& path_;
  tinygltf::Model& model_;
  std::vector<std::string>* warnings_;
};

const unsigned char* GltfReader::view_range(int bv_index, uint64_t offset, uint64_t need,
                                            const std::string& field, const std::string& what) {
  if (bv_index < 0 || size_t(bv_index) >= model_.bufferViews.size())
    fail(field, "bufferView " + std::to_string(bv_index) + " out of range (file has " +
                    std::to_string(model_.bufferViews.size()) + ")");
  const tinygltf::BufferView& bv = model_.bufferViews[bv_index];
  const std::string bv_field = idx("bufferViews", bv_index);
  if (bv.buffer < 0 || size_t(bv.buffer) >= model_.buffers.size())
    fail(bv_field + ".buffer", "buffer " + std::to_string(bv.buffer) + " out of range (file has " +
                                   std::to_string(model_.buffers.size()) + ")");
  const uint64_t buf_size = model_.buffers[bv.buffer].data.size();
  if (uint64_t(bv.byteOffset) > buf_size || uint64_t(bv.byteLength) > buf_size - bv.byteOffset)
    fail(bv_field, "byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " +
                       std::to_string(bv.byteLength) + " exceeds buffer " +
                       std::to_string(bv.buffer) + " (" + std::to_string(buf_size) + " bytes)");
  if (offset > bv.byteLength || need > bv.byteLength - offset)
    fail(field, what + " reads bytes [" + std::to_string(offset) + ", " +
                    std::to_string(offset + need) + ") of bufferView " + std::to_string(bv_index) +
                    ", which has " + std::to_string(bv.byteLength));
  return model_.buffers[bv.buffer].data.data() + bv.byteOffset + offset;
}

std::vector<double> GltfReader::read_accessor(int index, const std::string& usage,
                                              const AccessorRule& rule, size_t* count_out) {
  if (index < 0 || size_t(index) >= model_.accessors.size())
    fail(usage, "accessor " + std::to_string(index) + " out of range (file has " +
                    std::to_string(model_.accessors.size()) + " accessors)");
  const tinygltf::Accessor& a = model_.accessors[index];
  const std::string field = idx("accessors", index);
  const std::string used = " (used as " + usage + ")";
  if (a.type != rule.type)
    fail(field, std::string("type must be ") + type_name(rule.type) + ", got " + type_name(a.type) +
                    used);
  bool allowed = false;
  for (int c : rule.components) allowed |= (c == a.componentType);
  const bool is_float = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (allowed && !is_float) {
    allowed = a.normalized ? rule.allow_normalized_int : rule.allow_unnormalized_int;
  }
  if (allowed && is_float && a.normalized) allowed = false;  // [glTF §3.6.2.1]: not for FLOAT
  if (!allowed)
    fail(field, std::string("componentType ") + component_name(a.componentType) +
                    (a.normalized ? " (normalized)" : "") + " is not allowed" + used);
  const size_t ncomp = size_t(type_components(a.type));
  const size_t csize = size_t(component_size(a.componentType));
  const size_t elem = ncomp * csize;
  const size_t count = a.count;
  // An accessor without a bufferView has no bytes to bound its count: cap it before allocating
  // (2^26 elements = 1.5 GiB of doubles for a VEC3, far beyond a PRT mesh).
  if (count > kMaxAccessorCount)
    fail(field, "count " + std::to_string(count) + " exceeds the supported " +
                    std::to_string(kMaxAccessorCount) + used);
  const unsigned char* base = nullptr;
  int stride = 0;
  if (a.bufferView >= 0 && count > 0) {  // check the whole byte range before reading anything
    if (size_t(a.bufferView) >= model_.bufferViews.size())
      fail(field + ".bufferView", "bufferView " + std::to_string(a.bufferView) +
                                      " out of range (file has " +
                                      std::to_string(model_.bufferViews.size()) + ")");
    stride = a.ByteStride(model_.bufferViews[a.bufferView]);
    if (stride <= 0 || size_t(stride) < elem)
      fail(idx("bufferViews", a.bufferView) + ".byteStride",
           "byteStride " + std::to_string(model_.bufferViews[a.bufferView].byteStride) +
               " is invalid for " + std::to_string(elem) + "-byte elements" + used);
    const uint64_t need = uint64_t(stride) * (count - 1) + elem;  // count ≤ 2^26: no overflow
    base = view_range(a.bufferView, a.byteOffset, need, field,
                      "accessor (count " + std::to_string(count) + ")");
  }
  std::vector<double> out(count * ncomp, 0.0);  // bufferView absent: zeros [glTF §3.6.2.3]
  if (base) {
    for (size_t i = 0; i < count; ++i)
      for (size_t c = 0; c < ncomp; ++c)
        out[i * ncomp + c] =
            read_component(base + i * size_t(stride) + c * csize, a.componentType, a.normalized);
  }
  if (a.sparse.isSparse) {
    // [glTF §3.6.2.3]: `count` indices (tightly packed) name the elements replaced by `count`
    // tightly packed values of the accessor's own type.
    const std::string sfield = field + ".sparse";
    if (a.sparse.count < 1 || size_t(a.sparse.count) > count)
      fail(sfield + ".count", "must be in [1, " + std::to_string(count) + "], got " +
                                  std::to_string(a.sparse.count));
    const size_t n = size_t(a.sparse.count);
    const int ict = a.sparse.indices.componentType;
    if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(sfield + ".indices.componentType",
           std::string("must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, got ") +
               component_name(ict));
    if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
      fail(sfield, "negative byteOffset");
    const size_t isize = size_t(component_size(ict));
    const unsigned char* ip = view_range(a.sparse.indices.bufferView,
                                         uint64_t(a.sparse.indices.byteOffset), n * isize,
                                         sfield + ".indices", "sparse indices");
    const unsigned char* vp = view_range(a.sparse.values.bufferView,
                                         uint64_t(a.sparse.values.byteOffset), n * elem,
                                         sfield + ".values", "sparse values");
    for (size_t k = 0; k < n; ++k) {
      const double target = read_component(ip + k * isize, ict, false);
      if (target >= double(count))
        fail(sfield + ".indices", "index " + std::to_string(uint64_t(target)) + " at position " +
                                      std::to_string(k) + " out of range (accessor count " +
                                      std::to_string(count) + ")");
      for (size_t c = 0; c < ncomp; ++c)
        out[size_t(target) * ncomp + c] =
            read_component(vp + k * elem + c * csize, a.componentType, a.normalized);
    }
  }
  *count_out = count;
  return out;
}

glm::dmat4 GltfReader::local_matrix(int n) const {
  const tinygltf::Node& node = model_.nodes[n];
  const std::string f = idx("nodes", n);
  auto check = [&](const std::vector<double>& v, size_t len, const char* name) {
    if (!v.empty() && v.size() != len)
      fail(f + "." + name, "must have " + std::to_string(len) + " numbers, got " +
                               std::to_string(v.size()));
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
      for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[size_t(4 * c + r)];  // column-major
    return m;
  }
  glm::dmat4 t(1.0), r(1.0), s(1.0);
  if (!node.translation.empty())
    t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
  if (!node.rotation.empty()) {
    // glTF stores (x, y, z, w); glm::dquat's constructor takes (w, x, y, z).
    glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    const double len = glm::length(q);
    if (!(len > 0.0)) fail(f + ".rotation", "zero quaternion");
    r = glm::mat4_cast(q / len);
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
  const AccessorRule pos_rule{TINYGLTF_TYPE_VEC3,
                              C{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                              true, true};
  const AccessorRule nrm_rule{TINYGLTF_TYPE_VEC3,
                              C{TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                TINYGLTF_COMPONENT_TYPE_SHORT},
                              false, true};
  const AccessorRule idx_rule{TINYGLTF_TYPE_SCALAR,
                              C{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                              true, false};

  size_t nv = 0;
  const std::string pos_usage = base + ".attributes.POSITION";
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
      fail(pos_usage, "non-indexed primitive with " + std::to_string(nv) +
                          " vertices (not a multiple of 3)");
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
    for (size_t t = 0; t + 2 < prim.indices.size(); t += 3) std::swap(prim.indices[t + 1], prim.indices[t + 2]);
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
  for (size_t pi = 0; pi < model_.meshes[mi].primitives.size(); ++pi)
    read_primitive(mi, int(pi), world, out);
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
  if (nn == 0 && !model_.meshes.empty()) {
    warn("no nodes; each mesh loaded once, untransformed");
    for (size_t mi = 0; mi < model_.meshes.size(); ++mi) add_mesh(int(mi), glm::dmat4(1.0), -1, out);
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
      throw InputError(path, "", "truncated GLB: " + std::to_string(bytes.size()) +
                                     " bytes, the header alone is 12");
    throw InputError(path, "", "not a GLB file (bad magic)");
  }
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  const std::string json = binary ? glb_json_chunk(path, bytes, warnings) : bytes;
  precheck_json(path, json, binary, base_dir, warnings);

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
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
  if (!warn.empty()) emit_mesh_warning(warnings, path, "tinygltf: " + trim(warn));
  if (!ok) throw InputError(path, "", "tinygltf: " + trim(err.empty() ? "load failed" : err));

  Mesh mesh = GltfReader(path, model, warnings).read_scene();
  const MeshStats st = validate_mesh(mesh);
  if (st.zero_area_triangles)
    emit_mesh_warning(warnings, path,
                      std::to_string(st.zero_area_triangles) + " zero-area triangles (kept)");
  return mesh;
}

}  // namespace prt
