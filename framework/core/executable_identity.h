// prtlab/core/executable_identity.h — what identifies the code of a binary, for the precompute
// cache's keys (transfer/cache.h).
//
// The identity is a ContentHash of the executable file's bytes, every byte, except two ELF
// sections, which are zeroed first:
//   .note.gnu.build-id   the linker's hash of the whole output: it changes with any byte,
//                        the ones below included, and says nothing the other bytes do not.
//   .prtlab_lesson_glsl  the lesson's GLSL as built, the fallback of a binary copied out of its
//                        tree (render/shader_library.h). Only the renderer reads it; no
//                        precompute result depends on it.
// The lesson's GLSL is one zero-padded char[kLessonGlslBlockSize] in that section
// (core/embed_files.cmake, BLOCK_SIZE): its size and place in the binary do not depend on the
// text, and no code reads it but through its address (parse_embedded_block, another
// translation unit). The text comes after all code in its generated source, which is compiled
// without debug info, so no line number or debug record moves with it either. Relinking after
// a shader-only edit therefore changes only those two sections' bytes (tested on probe
// binaries linked like prtlab: ExecutableIdentity.ShaderOnlyRelinkKeepsTheIdentity) and the
// cache keeps every entry, while any edit of compiled code (the student's parts, the
// framework) changes other bytes and with them the identity.
//
// Were that to fail (a link-time optimiser folding the text into code, a toolchain that records
// something else), a shader edit would only cost a cache miss, and the probe test fails.
// Conservative by construction: a file that is not a well-formed 64-bit little-endian ELF (a
// section table or name out of bounds, a section past the end of the file) is hashed whole,
// and a section of either name is zeroed only if it holds what it should and nothing else: one
// GNU build-id note; exactly one block of read-only data, no code, nothing writable.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace prt {

/// The lesson's GLSL section; framework/transfer/CMakeLists.txt (prtlab_add_lesson) spells the
/// same name and size.
inline constexpr std::string_view kLessonGlslSection = ".prtlab_lesson_glsl";
inline constexpr size_t kLessonGlslBlockSize = 65536;

/// A byte range of an executable file that its identity leaves out.
struct UnhashedRange {
  std::string section;
  size_t offset = 0;
  size_t size = 0;
};

/// The ranges executable_identity_hash zeros in the ELF image `file` (see the header comment);
/// empty when it is not a well-formed ELF64 (everything is then hashed).
std::vector<UnhashedRange> unhashed_ranges(std::string_view file);

/// ContentHash hex of `file` with unhashed_ranges(file) zeroed.
std::string executable_identity_hash(std::string file);

}  // namespace prt
