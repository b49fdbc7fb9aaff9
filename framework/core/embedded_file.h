// prtlab/core/embedded_file.h — a text file compiled into the binary (the framework's GLSL, a
// lesson's GLSL as it was built), so that a binary copied or installed anywhere still has it.
//
// The data is generated at build time by core/embed_files.cmake (CMake: prtlab_embed_files in
// core/CMakeLists.txt): nothing is read from the source tree at run time. The framework's files
// are raw string literals; the lesson's are one fixed-size block (parse_embedded_block), kept
// out of the executable's identity (core/executable_identity.h) so a shader edit does not
// invalidate the precompute cache.
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

namespace prt {

struct EmbeddedFile {
  std::string_view name;  ///< the file name, as `#include "name"` spells it
  std::string_view path;  ///< where it came from, relative to the source root (for messages)
  std::string_view text;  ///< the file's bytes as built
};

/// The file called `name` in `files`, or nullptr.
inline const EmbeddedFile* find_embedded(const std::vector<EmbeddedFile>& files,
                                         std::string_view name) {
  for (const EmbeddedFile& f : files)
    if (f.name == name) return &f;
  return nullptr;
}

/// The files of a block written by embed_files.cmake with BLOCK_SIZE: "name\0path\0text\0" per
/// file, then an empty name (the zero padding). The views point into block. A block that ends
/// inside a record (no terminating zero) yields the records before it.
std::vector<EmbeddedFile> parse_embedded_block(const char* block, size_t size);

}  // namespace prt
