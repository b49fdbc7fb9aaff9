// prtlab/mesh/gltf_accessor.h — bounds-checked reading of glTF accessors (internal to mesh/).
//
// tinygltf 2.7 hands out raw buffers; this reads one accessor into doubles the way [glTF] says:
// byteStride through Accessor::ByteStride(), bufferView absent → zeros, sparse substitution
// applied, normalised integers mapped by [glTF §3.11]. Every byte range (bufferView within its
// buffer, accessor within its bufferView, sparse indices and values within theirs) is checked
// against the bytes actually loaded before anything is read. References: see gltf_loader.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace prt::gltf {

/// "what[i]", the glTF path of one array element, e.g. index_path("accessors", 3).
inline std::string index_path(const char* what, size_t i) {
  return std::string(what) + "[" + std::to_string(i) + "]";
}

/// An accessor may hold at most this many elements (2^26 VEC3 elements are 1.5 GiB of doubles,
/// far beyond a PRT mesh; core/limits.h's vertex limit is lower still).
constexpr size_t kMaxAccessorCount = size_t(1) << 26;

/// Which encodings an accessor may use for one purpose.
struct AccessorRule {
  int type;                     ///< TINYGLTF_TYPE_*
  std::vector<int> components;  ///< allowed TINYGLTF_COMPONENT_TYPE_*
  bool allow_unnormalized_int;  ///< integer values read as-is (indices, [Quant] positions)
  bool allow_normalized_int;    ///< integer values mapped by [glTF §3.11]
};

class AccessorReader {
 public:
  /// file_bytes: the size of the file with its buffers (JSON + every buffer). An accessor
  /// without a bufferView (zeros plus its sparse values) may hold at most that many elements:
  /// its count has no bytes behind it, and nothing real is described more compactly — without
  /// this, a count of 2^26 − 1 in a 1 KB file allocates gigabytes.
  AccessorReader(const std::string& path, const tinygltf::Model& model, uint64_t file_bytes)
      : path_(path), model_(model), file_bytes_(file_bytes) {}

  /// Accessor `index`, referenced from `usage` (a glTF path used in errors), as count × components
  /// doubles, row by row. InputError(path, "accessors[i]…" or usage, …) on a bad reference, type,
  /// component type or byte range.
  std::vector<double> read(int index, const std::string& usage, const AccessorRule& rule,
                           size_t* count_out) const;

 private:
  /// Pointer to [offset, offset + need) of bufferView `bv_index`, after checking the view against
  /// its buffer and the range against the view.
  const unsigned char* view_range(int bv_index, uint64_t offset, uint64_t need,
                                  const std::string& field, const std::string& what) const;
  [[noreturn]] void fail(const std::string& field, const std::string& what) const;

  const std::string& path_;
  const tinygltf::Model& model_;
  uint64_t file_bytes_;
};

}  // namespace prt::gltf
