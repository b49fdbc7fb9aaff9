// The read side of core/npy.h: the header parsed as numpy parses it, then the payload read
// straight into the array's buffer (read_file_at), so a large array is in memory once; and
// read_npy_info, the header alone, for what only needs the shape and dtype (`prtlab info DIR`
// checks every listed array's header against meta.json after hashing it: it read each file a
// second time, whole, for those few bytes).
#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "core/error.h"
#include "core/file_io.h"
#include "core/limits.h"
#include "core/npy.h"

namespace prt {
namespace {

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

NpyInfo read_npy_info(const std::string& path) {
  const uint64_t file_size = regular_file_size(path);
  std::string data(static_cast<size_t>(std::min<uint64_t>(file_size, kNpyPrefixBytes)), '\0');
  read_file_at(path, 0, data.data(), data.size());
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
  if (offset + header_len > file_size) throw InputError(path, "", "truncated .npy header");
  if (header_len > kNpyMaxHeaderBytes)
    throw InputError(path, "header",
                     "a header of " + std::to_string(header_len) + " bytes (numpy writes < 100; " +
                         "more than " + std::to_string(kNpyMaxHeaderBytes) + " is refused)");
  if (offset + header_len > data.size()) {  // a long header: read the rest of it
    data.resize(offset + header_len);
    read_file_at(path, 0, data.data(), data.size());
  }
  const std::string header = data.substr(offset, header_len);
  NpyInfo a;
  a.data_offset = offset + header_len;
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
  uint64_t expected = npy_item_size(a.type);
  for (size_t dim : a.shape)
    if (!checked_mul(expected, dim, &expected))
      throw InputError(path, "shape", "(" + shape + ") has more elements than fit in 64 bits");
  const uint64_t have = file_size - a.data_offset;
  if (have != expected)
    throw InputError(path, "shape",
                     "payload has " + std::to_string(have) + " bytes, the shape needs " +
                         std::to_string(expected) + " (truncated file?)");
  a.payload_bytes = static_cast<size_t>(expected);
  return a;
}

NpyArray read_npy(const std::string& path) {
  const NpyInfo info = read_npy_info(path);
  NpyArray a;
  a.type = info.type;
  a.shape = info.shape;
  a.bytes.resize(info.payload_bytes);
  read_file_at(path, info.data_offset, a.bytes.data(), a.bytes.size());
  return a;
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
