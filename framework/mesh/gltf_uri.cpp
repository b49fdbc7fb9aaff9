#include "mesh/gltf_uri.h"

#include <cctype>

#include "core/error.h"

namespace prt::gltf {
namespace {

std::string cut(const std::string& s) {
  return s.size() <= 48 ? s : s.substr(0, 40) + "… (" + std::to_string(s.size()) + " characters)";
}

bool is_base64_char(unsigned char c) { return std::isalnum(c) || c == '+' || c == '/'; }

}  // namespace

void check_data_uri(const std::string& path, const std::string& field, const std::string& uri,
                    int64_t byte_length) {
  auto fail = [&](const std::string& what) {
    throw InputError(path, field, "data URI '" + cut(uri) + "': " + what);
  };
  const size_t comma = uri.find(',');
  if (comma == std::string::npos) fail("no ',' before the data");
  const std::string head = uri.substr(0, comma);  // "data:<mime>;base64"
  static const char* kMimes[] = {"application/octet-stream",
                                 "application/gltf-buffer",
                                 "image/png",
                                 "image/jpeg",
                                 "image/bmp",
                                 "image/gif",
                                 "text/plain"};
  bool known = false;
  for (const char* m : kMimes) known = known || head == std::string("data:") + m + ";base64";
  if (!known)
    fail(
        "expected data:application/octet-stream;base64,… (or gltf-buffer; only base64 data "
        "is supported)");
  const size_t n = uri.size() - comma - 1;
  size_t pad = 0;
  for (size_t i = comma + 1; i < uri.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(uri[i]);
    if (c == '=' && uri.size() - i <= 2) {
      ++pad;
      continue;
    }
    if (!is_base64_char(c) || pad)
      fail("character " + std::to_string(i - comma - 1) + " of the data is not base64");
  }
  if ((n % 4 == 1) || (pad && n % 4 != 0)) fail("the base64 data is cut short");
  const uint64_t bytes = uint64_t(n / 4) * 3 + (n % 4 ? n % 4 - 1 : 0) - pad;
  if (byte_length >= 0 && bytes != uint64_t(byte_length))
    fail("holds " + std::to_string(bytes) + " bytes, byteLength says " +
         std::to_string(byte_length));
}

std::string shorten_data_uris(const std::string& msg) {
  std::string out;
  size_t at = 0;
  for (size_t d; (d = msg.find("data:", at)) != std::string::npos;) {
    size_t e = d;
    while (e < msg.size() && !std::isspace(static_cast<unsigned char>(msg[e]))) ++e;
    out += msg.substr(at, d - at) + cut(msg.substr(d, e - d));
    at = e;
  }
  return out + msg.substr(at);
}

}  // namespace prt::gltf
