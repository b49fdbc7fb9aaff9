// prtlab/mesh/tests/gltf_writer.h — builds small glTF files by hand for the loader tests.
//
// Deliberately independent of tinygltf: JSON through nlohmann, binary data appended to one
// buffer, written as .gltf with a base64 data URI, as .gltf + .bin, or as a .glb assembled
// byte by byte [glTF §4.4]. Nothing checks what is added, so tests can build malformed files.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace prt::testing_gltf {

constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125,
              kFloat = 5126;

inline std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v =
        uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8 | uint8_t(in[i + 2]);
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  if (i + 1 == in.size()) {
    const uint32_t v = uint32_t(uint8_t(in[i])) << 16;
    out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const uint32_t v = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8;
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

template <typename T>
std::string bytes_of(const std::vector<T>& v) {
  std::string s(v.size() * sizeof(T), '\0');
  if (!v.empty()) std::memcpy(&s[0], v.data(), s.size());
  return s;
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

struct GltfWriter {
  nlohmann::json j = {{"asset", {{"version", "2.0"}}}};
  std::string bin;  ///< buffer 0

  /// Appends bytes (4-aligned) and a bufferView over them; returns the view index.
  int add_view(const std::string& bytes, int stride = 0) {
    while (bin.size() % 4) bin += '\0';
    nlohmann::json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (stride) v["byteStride"] = stride;
    bin += bytes;
    j["bufferViews"].push_back(v);
    return int(j["bufferViews"].size()) - 1;
  }
  /// Adds an accessor; view < 0 leaves out "bufferView". Returns its index.
  int add_accessor(int view, int component_type, size_t count, const std::string& type,
                   size_t byte_offset = 0, bool normalized = false) {
    nlohmann::json a = {{"componentType", component_type}, {"count", count}, {"type", type}};
    if (view >= 0) a["bufferView"] = view;
    if (byte_offset) a["byteOffset"] = byte_offset;
    if (normalized) a["normalized"] = true;
    j["accessors"].push_back(a);
    return int(j["accessors"].size()) - 1;
  }
  int add_vec3(const std::vector<float>& xyz) {
    return add_accessor(add_view(bytes_of(xyz)), kFloat, xyz.size() / 3, "VEC3");
  }
  template <typename T>
  int add_indices(const std::vector<T>& idx, int component_type) {
    return add_accessor(add_view(bytes_of(idx)), component_type, idx.size(), "SCALAR");
  }
  /// Appends a mesh with these primitives; returns its index.
  int add_mesh(const nlohmann::json& primitives) {
    j["meshes"].push_back({{"primitives", primitives}});
    return int(j["meshes"].size()) - 1;
  }
  int add_node(const nlohmann::json& node) {
    j["nodes"].push_back(node);
    return int(j["nodes"].size()) - 1;
  }
  /// One scene holding these root nodes, made the default.
  void set_scene(const std::vector<int>& roots) {
    j["scenes"] = nlohmann::json::array({{{"nodes", roots}}});
    j["scene"] = 0;
  }
  /// Convenience: one mesh, one node, one scene.
  void single(const nlohmann::json& primitive) {
    add_mesh(nlohmann::json::array({primitive}));
    set_scene({add_node({{"mesh", int(j["meshes"].size()) - 1}})});
  }

  nlohmann::json with_buffer(const std::string& uri) const {
    nlohmann::json out = j;
    if (!bin.empty()) {
      nlohmann::json b = {{"byteLength", bin.size()}};
      if (!uri.empty()) b["uri"] = uri;
      out["buffers"] = nlohmann::json::array({b});
    }
    return out;
  }
  /// .gltf with the buffer as a base64 data URI.
  std::string write_embedded(const std::string& path) const {
    write_bytes(path, with_buffer("data:application/octet-stream;base64," + base64(bin)).dump());
    return path;
  }
  /// .gltf plus a .bin beside it named bin_name.
  std::string write_with_bin(const std::string& path, const std::string& dir,
                             const std::string& bin_name) const {
    write_bytes(dir + "/" + bin_name, bin);
    write_bytes(path, with_buffer(bin_name).dump());
    return path;
  }
  /// GLB bytes [glTF §4.4]: header, JSON chunk (space-padded), BIN chunk (zero-padded).
  std::string glb() const {
    std::string json = with_buffer("").dump();
    while (json.size() % 4) json += ' ';
    std::string b = bin;
    while (b.size() % 4) b += '\0';
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const uint32_t total =
        12 + 8 + uint32_t(json.size()) + (b.empty() ? 0 : 8 + uint32_t(b.size()));
    std::string out = "glTF" + u32(2) + u32(total) + u32(uint32_t(json.size())) + "JSON" + json;
    if (!b.empty()) out += u32(uint32_t(b.size())) + std::string("BIN") + '\0' + b;
    return out;
  }
  std::string write_glb(const std::string& path) const {
    write_bytes(path, glb());
    return path;
  }
};

}  // namespace prt::testing_gltf
