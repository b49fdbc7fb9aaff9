#include "core/npy.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/file_io.h"
#include "core/half.h"
#include "core/limits.h"

namespace prt {
namespace {

size_t item_size(NpyType t) {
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
  out.append(static_cast<const char*>(data), product(shape) * item_size(type));
  write_file_atomic(path, out);
}

// The header: the Python dict literal numpy writes, {'descr': '<f8', 'fortran_order': False,
// 'shape': (3, 4), } padded with spaces and a newline. Parsed as a whole, token by token, as
// numpy reads it (ast.literal_eval, then exactly these three keys): a search for "'shape'" took
// one inside another key's string value, took the first of a key given twice (numpy the last),
// and read a dimension "0x1" as 0.
struct NpyHeader {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::string> shape;  ///< the dimensions' digits
};

NpyHeader parse_header(const std::string& h, const std::string& path) {
  size_t i = 0;
  auto fail = [&](const std::string& field, const std::string& what) -> InputError {
    return InputError(path, field, what + " (at byte " + std::to_string(i) + " of the header)");
  };
  auto skip = [&] {
    while (i < h.size() && (h[i] == ' ' || h[i] == '\t' || h[i] == '\n' || h[i] == '\r')) ++i;
  };
  auto expect = [&](char c, const std::string& field) {
    skip();
    if (i >= h.size() || h[i] != c)
      throw fail(field, std::string("malformed .npy header: expected '") + c + "'");
    ++i;
  };
  auto string = [&](const std::string& field) {
    skip();
    if (i >= h.size() || (h[i] != '\'' && h[i] != '"'))
      throw fail(field, "malformed .npy header: expected a string");
    const char q = h[i++];
    const size_t e = h.find(q, i);
    if (e == std::string::npos) throw fail(field, "unterminated string");
    std::string v = h.substr(i, e - i);
    if (v.find('\\') != std::string::npos) throw fail(field, "escapes are not supported");
    i = e + 1;
    return v;
  };
  NpyHeader out;
  std::vector<std::string> seen;
  expect('{', "");
  for (;;) {
    skip();
    if (i < h.size() && h[i] == '}') break;
    const std::string key = string("");
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      throw fail(key, "given twice in the .npy header");
    seen.push_back(key);
    expect(':', key);
    skip();
    if (key == "descr") {
      out.descr = string(key);
    } else if (key == "fortran_order") {
      if (h.compare(i, 4, "True") == 0) {
        out.fortran_order = true, i += 4;
      } else if (h.compare(i, 5, "False") == 0) {
        i += 5;
      } else {
        throw fail(key, "expected True or False");
      }
    } else if (key == "shape") {
      expect('(', key);
      for (;;) {
        skip();
        if (i < h.size() && h[i] == ')') break;
        const size_t b = i;
        while (i < h.size() && h[i] >= '0' && h[i] <= '9') ++i;
        const size_t e = i;
        skip();
        if (e == b || i >= h.size() || (h[i] != ',' && h[i] != ')'))
          throw fail(key, "bad dimension '" +
                              h.substr(b, std::min<size_t>(h.find_first_of(",)", b) - b, 40)) +
                              "'");
        out.shape.push_back(h.substr(b, e - b));
        if (h[i] == ',') ++i;
      }
      ++i;  // ')'
    } else {
      throw fail(key,
                 "unexpected key in the .npy header (numpy writes descr, fortran_order, "
                 "shape)");
    }
    skip();
    if (i < h.size() && h[i] == ',') {
      ++i;
      continue;
    }
    skip();
    if (i < h.size() && h[i] == '}') break;
    throw fail(key, "malformed .npy header: expected ',' or '}'");
  }
  ++i;  // '}'
  skip();
  if (i != h.size()) throw fail("", "malformed .npy header: text after the dict");
  for (const char* k : {"descr", "fortran_order", "shape"})
    if (std::find(seen.begin(), seen.end(), k) == seen.end())
      throw InputError(path, k, "missing from the .npy header");
  return out;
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

NpyArray read_npy(const std::string& path) {
  std::string data = read_file(path);
  if (data.size() < 10 || std::memcmp(data.data(), "\x93NUMPY", 6) != 0)
    throw InputError(path, "", "not a .npy file (missing \\x93NUMPY magic)");
  int major = static_cast<uint8_t>(data[6]);
  size_t header_len, offset;
  if (major == 1) {
    header_len = static_cast<uint8_t>(data[8]) | (static_cast<uint8_t>(data[9]) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (data.size() < 12) throw InputError(path, "", "truncated .npy header");
    header_len = 0;
    for (int i = 0; i < 4; ++i) header_len |= size_t(static_cast<uint8_t>(data[8 + i])) << (8 * i);
    offset = 12;
  } else {
    throw InputError(path, "version", "unsupported .npy version " + std::to_string(major));
  }
  if (offset + header_len > data.size()) throw InputError(path, "", "truncated .npy header");
  std::string header = data.substr(offset, header_len);
  NpyArray a;
  const NpyHeader hd = parse_header(header, path);
  const std::string& d = hd.descr;
  if (d == "<f2")
    a.type = NpyType::F16;
  else if (d == "<f4")
    a.type = NpyType::F32;
  else if (d == "<f8")
    a.type = NpyType::F64;
  else if (d == "<i4")
    a.type = NpyType::I32;
  else if (d == "<u4")
    a.type = NpyType::U32;
  else if (d == "|u1" || d == "<u1")
    a.type = NpyType::U8;
  else
    throw InputError(path, "descr",
                     "unsupported dtype '" + d + "' (want <f2, <f4, <f8, <i4, <u4 or |u1)");
  if (hd.fortran_order)
    throw InputError(path, "fortran_order",
                     "Fortran-ordered arrays are not supported; save with np.ascontiguousarray");
  std::string shape;
  for (const std::string& tok : hd.shape) {
    shape += (shape.empty() ? "" : ", ") + tok;
    errno = 0;
    const unsigned long long v = std::strtoull(tok.c_str(), nullptr, 10);
    if (errno == ERANGE) throw InputError(path, "shape", "bad dimension '" + tok + "'");
    a.shape.push_back(static_cast<size_t>(v));
  }
  // The shape's product and byte count, without wrapping: (2^32, 2^32, 1) must not pass as 0.
  uint64_t expected = item_size(a.type);
  for (size_t dim : a.shape)
    if (!checked_mul(expected, dim, &expected))
      throw InputError(path, "shape", "(" + shape + ") has more elements than fit in 64 bits");
  size_t have = data.size() - offset - header_len;
  if (have != expected)
    throw InputError(path, "shape",
                     "payload has " + std::to_string(have) + " bytes, the shape needs " +
                         std::to_string(expected) + " (truncated file?)");
  a.bytes.assign(data.begin() + static_cast<long>(offset + header_len), data.end());
  return a;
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

NpyArray read_npy_checked(const std::string& path, const std::vector<long>& expected) {
  NpyArray a = read_npy(path);
  auto shape_str = [](const std::vector<size_t>& s) {
    std::string r = "(";
    for (size_t i = 0; i < s.size(); ++i) r += (i ? ", " : "") + std::to_string(s[i]);
    return r + ")";
  };
  bool ok = a.shape.size() == expected.size();
  for (size_t i = 0; ok && i < expected.size(); ++i)
    if (expected[i] >= 0 && a.shape[i] != static_cast<size_t>(expected[i])) ok = false;
  if (!ok) {
    std::string want = "(";
    for (size_t i = 0; i < expected.size(); ++i)
      want +=
          (i ? ", " : "") + (expected[i] < 0 ? std::string("any") : std::to_string(expected[i]));
    throw InputError(path, "shape", "expected " + want + "), got " + shape_str(a.shape));
  }
  return a;
}

}  // namespace prt
