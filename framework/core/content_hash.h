// prtlab/core/content_hash.h — keys for the content-addressed cache.
//
// A 128-bit hash (two independent 64-bit FNV-1a lanes with different offsets and a final
// avalanche) over the bytes of a stage's inputs. Not cryptographic: it guards against stale
// caches, not against an adversary. Feed values with add(); hex() gives 32 lowercase digits.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace prt {
class ContentHash {
 public:
  ContentHash& add_bytes(const void* data, size_t n);
  ContentHash& add(const std::string& s);  ///< length-prefixed, so ("ab","c") != ("a","bc")
  ContentHash& add(double v);
  ContentHash& add(int64_t v);
  template <typename T>
  ContentHash& add_vector(const std::vector<T>& v) {
    add(static_cast<int64_t>(v.size()));
    return add_bytes(v.data(), v.size() * sizeof(T));
  }
  std::string hex() const;

 private:
  uint64_t a_ = 0xcbf29ce484222325ull, b_ = 0x84222325cbf29ce4ull;
};
}  // namespace prt
