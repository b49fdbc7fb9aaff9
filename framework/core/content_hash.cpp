#include "core/content_hash.h"

#include <cstdio>
#include <cstring>

namespace prt {

static uint64_t mix(uint64_t x) {  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

ContentHash& ContentHash::add_bytes(const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) {
    a_ = (a_ ^ p[i]) * 0x100000001b3ull;
    b_ = (b_ ^ p[i]) * 0x100000001b3ull + 0x9e3779b97f4a7c15ull;
  }
  return *this;
}
ContentHash& ContentHash::add(const std::string& s) {
  add(static_cast<int64_t>(s.size()));
  return add_bytes(s.data(), s.size());
}
ContentHash& ContentHash::add(double v) { return add_bytes(&v, sizeof v); }
ContentHash& ContentHash::add(int64_t v) { return add_bytes(&v, sizeof v); }

std::string ContentHash::hex() const {
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(mix(a_)),
                static_cast<unsigned long long>(mix(b_ ^ a_)));
  return buf;
}

}  // namespace prt
