#include "core/embedded_file.h"

#include <cstring>

namespace prt {

std::vector<EmbeddedFile> parse_embedded_block(const char* block, size_t size) {
  std::vector<EmbeddedFile> files;
  size_t at = 0;
  // The next zero-terminated field from `at`, or false when the block ends first.
  auto field = [&](std::string_view* out) {
    const void* end = at < size ? std::memchr(block + at, '\0', size - at) : nullptr;
    if (!end) return false;
    const size_t n = static_cast<const char*>(end) - (block + at);
    *out = std::string_view(block + at, n);
    at += n + 1;
    return true;
  };
  EmbeddedFile f;
  while (field(&f.name) && !f.name.empty() && field(&f.path) && field(&f.text)) files.push_back(f);
  return files;
}

}  // namespace prt
