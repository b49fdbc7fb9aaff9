#include "core/limits.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include "core/error.h"

namespace prt {
namespace {

struct LimitInfo {
  const char* variable;
  uint64_t default_value;
};

LimitInfo info(Limit limit) {
  switch (limit) {
    case Limit::ImagePixels:
      return {"PRTLAB_MAX_IMAGE_PIXELS", uint64_t(1) << 27};
    case Limit::MeshVertices:
      return {"PRTLAB_MAX_VERTICES", uint64_t(1) << 24};
    case Limit::FaceCorners:
      return {"PRTLAB_MAX_FACE_CORNERS", 4096};
    case Limit::ArrayBytes:
      return {"PRTLAB_MAX_ARRAY_BYTES", uint64_t(1) << 30};
  }
  assert_fail("known Limit", __FILE__, __LINE__, "unknown Limit");
}

}  // namespace

const char* limit_variable(Limit limit) { return info(limit).variable; }

uint64_t limit_value(Limit limit) {
  const LimitInfo li = info(limit);
  const char* env = std::getenv(li.variable);
  if (!env) return li.default_value;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(env, &end, 10);
  if (*env == '\0' || *env == '-' || *end != '\0' || errno != 0 || v == 0)
    throw InputError(li.variable, "",
                     std::string("expected a positive integer, got '") + env + "'");
  return v;
}

std::string limit_note(Limit limit) {
  return "the limit is " + std::to_string(limit_value(limit)) + "; " + limit_variable(limit) +
         " raises it";
}

std::string format_limit(double bound) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", bound);
  return buf;
}

void check_array_bytes(uint64_t a, uint64_t b, uint64_t elem, const std::string& file,
                       const std::string& field, const std::string& what) {
  uint64_t ab = 0, bytes = 0;
  const bool fits = checked_mul(a, b, &ab) && checked_mul(ab, elem, &bytes);
  if (fits && bytes <= limit_value(Limit::ArrayBytes)) return;
  throw InputError(file, field,
                   what + ": " + std::to_string(a) + " x " + std::to_string(b) + " x " +
                       std::to_string(elem) + " bytes" +
                       (fits ? " = " + std::to_string(bytes) : std::string(" (over 2^64)")) + "; " +
                       limit_note(Limit::ArrayBytes));
}

bool checked_mul(uint64_t a, uint64_t b, uint64_t* out) {
  return !__builtin_mul_overflow(a, b, out);
}

}  // namespace prt
