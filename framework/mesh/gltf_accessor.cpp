#include "mesh/gltf_accessor.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"

namespace prt::gltf {
namespace {

int component_size(int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return 8;
    default:
      return 0;
  }
}

const char* component_name(int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT:
      return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return "DOUBLE";
    default:
      return "unknown";
  }
}

int type_components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    default:
      return "a matrix or unknown type";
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
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? p[0] / 255.0 : p[0];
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
    default:
      return 0.0;  // excluded by the rule check
  }
}

std::string idx(const char* what, size_t i) { return index_path(what, i); }

}  // namespace

void AccessorReader::fail(const std::string& field, const std::string& what) const {
  throw InputError(path_, field, what);
}

const unsigned char* AccessorReader::view_range(int bv_index, uint64_t offset, uint64_t need,
                                                const std::string& field,
                                                const std::string& what) const {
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

std::vector<double> AccessorReader::read(int index, const std::string& usage,
                                         const AccessorRule& rule, size_t* count_out) const {
  if (index < 0 || size_t(index) >= model_.accessors.size())
    fail(usage, "accessor " + std::to_string(index) + " out of range (file has " +
                    std::to_string(model_.accessors.size()) + " accessors)");
  const tinygltf::Accessor& a = model_.accessors[index];
  const std::string field = idx("accessors", index);
  const std::string used = " (used as " + usage + ")";
  if (a.type != rule.type)
    fail(field,
         std::string("type must be ") + type_name(rule.type) + ", got " + type_name(a.type) + used);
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
  if (a.bufferView < 0 && count > file_bytes_)
    fail(field, "count " + std::to_string(count) + " without a bufferView exceeds the " +
                    std::to_string(file_bytes_) +
                    " bytes of the file and its buffers (an accessor without data may not "
                    "describe more elements than the file has bytes)" +
                    used);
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
      fail(sfield + ".count",
           "must be in [1, " + std::to_string(count) + "], got " + std::to_string(a.sparse.count));
    const size_t n = size_t(a.sparse.count);
    const int ict = a.sparse.indices.componentType;
    if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(sfield + ".indices.componentType",
           std::string("must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, got ") +
               component_name(ict));
    if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
      fail(sfield, "negative byteOffset");
    const size_t isize = size_t(component_size(ict));
    const unsigned char* ip =
        view_range(a.sparse.indices.bufferView, uint64_t(a.sparse.indices.byteOffset), n * isize,
                   sfield + ".indices", "sparse indices");
    const unsigned char* vp =
        view_range(a.sparse.values.bufferView, uint64_t(a.sparse.values.byteOffset), n * elem,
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

}  // namespace prt::gltf
