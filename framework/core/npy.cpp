#include "core/npy.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "core/error.h"
#include "core/file_io.h"
#include "core/half.h"
#include "core/limits.h"

namespace prt {

size_t npy_item_size(NpyType t) {
  switch (t) {
    case NpyType::F32:
    case NpyType::I32:
    case NpyType::U32:
      return 4;
    case NpyType::F64:
      return 8;
    case NpyType::F16:
      return 2;
    case NpyType::U8:
      return 1;
  }
  return 0;
}

namespace {

size_t product(const std::vector<size_t>& shape) {
  size_t n = 1;
  for (size_t d : shape) n *= d;
  return n;
}

void write_raw(const std::string& path, NpyType type, const void* data,
               const std::vector<size_t>& shape) {
  std::ostringstream h;
  h << "{'descr': '" << npy_descr(type) << "', 'fortran_order': False, 'shape': (";
  for (size_t i = 0; i < shape.size(); ++i)
    h << shape[i] << (shape.size() == 1 || i + 1 < shape.size() ? "," : "");
  h << "), }";
  std::string header = h.str();
  // Pad so that magic(6) + version(2) + len(2) + header + '\n' is a multiple of 64.
  size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::string out;
  out.append("\x93NUMPY", 6);
  out.push_back('\x01');
  out.push_back('\x00');
  uint16_t len = static_cast<uint16_t>(header.size());
  out.push_back(static_cast<char>(len & 0xff));
  out.push_back(static_cast<char>(len >> 8));
  out += header;
  out.append(static_cast<const char*>(data), product(shape) * npy_item_size(type));
  write_file_atomic(path, out);
}

}  // namespace

const char* npy_descr(NpyType t) {
  switch (t) {
    case NpyType::F16:
      return "<f2";
    case NpyType::F32:
      return "<f4";
    case NpyType::F64:
      return "<f8";
    case NpyType::I32:
      return "<i4";
    case NpyType::U32:
      return "<u4";
    case NpyType::U8:
      return "|u1";
  }
  return "?";
}

size_t NpyArray::size() const { return product(shape); }

template <typename Out>
static std::vector<Out> convert(const NpyArray& a) {
  std::vector<Out> v(a.size());
  const uint8_t* p = a.bytes.data();
  for (size_t i = 0; i < v.size(); ++i) {
    switch (a.type) {
      case NpyType::F16: {
        uint16_t h;
        std::memcpy(&h, p + 2 * i, 2);
        v[i] = static_cast<Out>(half_to_float(h));
        break;
      }
      case NpyType::F32: {
        float x;
        std::memcpy(&x, p + 4 * i, 4);
        v[i] = static_cast<Out>(x);
        break;
      }
      case NpyType::F64: {
        double x;
        std::memcpy(&x, p + 8 * i, 8);
        v[i] = static_cast<Out>(x);
        break;
      }
      case NpyType::I32: {
        int32_t x;
        std::memcpy(&x, p + 4 * i, 4);
        v[i] = static_cast<Out>(x);
        break;
      }
      case NpyType::U32: {
        uint32_t x;
        std::memcpy(&x, p + 4 * i, 4);
        v[i] = static_cast<Out>(x);
        break;
      }
      case NpyType::U8:
        v[i] = static_cast<Out>(p[i]);
        break;
    }
  }
  return v;
}
std::vector<double> NpyArray::to_f64() const { return convert<double>(*this); }
std::vector<float> NpyArray::to_f32() const { return convert<float>(*this); }
std::vector<uint16_t> NpyArray::f16_bits() const {
  PRT_ASSERT(type == NpyType::F16, "NpyArray::f16_bits: a <f2 array");
  std::vector<uint16_t> h(size());
  std::memcpy(h.data(), bytes.data(), h.size() * sizeof(uint16_t));  // little-endian host
  return h;
}

void write_npy(const std::string& p, const float* d, const std::vector<size_t>& s) {
  write_raw(p, NpyType::F32, d, s);
}
void write_npy(const std::string& p, const double* d, const std::vector<size_t>& s) {
  write_raw(p, NpyType::F64, d, s);
}
void write_npy(const std::string& p, const int32_t* d, const std::vector<size_t>& s) {
  write_raw(p, NpyType::I32, d, s);
}
void write_npy(const std::string& p, const uint32_t* d, const std::vector<size_t>& s) {
  write_raw(p, NpyType::U32, d, s);
}
void write_npy(const std::string& p, const uint8_t* d, const std::vector<size_t>& s) {
  write_raw(p, NpyType::U8, d, s);
}

void write_npy_f16(const std::string& path, const float* data, const std::vector<size_t>& shape) {
  std::vector<uint16_t> h(product(shape));
  for (size_t i = 0; i < h.size(); ++i) {
    if (std::isfinite(data[i]) && std::fabs(data[i]) > kHalfMax) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "%.9g exceeds float16's largest finite value %g (it would be stored as Inf); "
                    "store this array as float32",
                    double(data[i]), double(kHalfMax));
      throw InputError(path, "entry " + std::to_string(i), buf);
    }
    h[i] = float_to_half(data[i]);
  }
  write_raw(path, NpyType::F16, h.data(), shape);
}

std::string npy_index(const std::vector<size_t>& shape, size_t flat) {
  if (shape.empty()) return "entry ()";
  std::vector<size_t> idx(shape.size());
  for (size_t d = shape.size(); d-- > 0;) {
    const size_t n = shape[d] ? shape[d] : 1;
    idx[d] = flat % n;
    flat /= n;
  }
  std::string s = "entry (";
  for (size_t d = 0; d < idx.size(); ++d) s += (d ? ", " : "") + std::to_string(idx[d]);
  return s + ")";
}

void check_npy_magnitude(const NpyArray& a, const std::string& path, double bound) {
  const std::vector<double> v = a.to_f64();
  for (size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i]) && std::fabs(v[i]) <= bound) continue;
    char buf[200];
    if (std::isfinite(v[i]))
      std::snprintf(buf, sizeof buf,
                    "value %.9g exceeds %g in magnitude (sums of such values would overflow "
                    "float; core/limits.h)",
                    v[i], bound);
    else
      std::snprintf(buf, sizeof buf, "value %s is not finite",
                    std::isnan(v[i]) ? "NaN"
                    : v[i] > 0       ? "+Inf"
                                     : "-Inf");
    throw InputError(path, npy_index(a.shape, i), buf);
  }
}

}  // namespace prt
