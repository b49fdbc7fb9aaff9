// identity_probe — a small executable linked the way prtlab is: a static library holding a
// lesson's GLSL block (prtlab_embed_files with the BLOCK_SIZE and SECTION of prtlab_add_lesson)
// and code that reads it through lesson_builtin_shaders(). Prints its executable identity
// (core/executable_identity.h) on the first line, then the text of its first embedded file.
// framework/core/CMakeLists.txt links three: a and b differ only in the GLSL (a shader-only
// edit), c only in a constant of this file (a code edit). executable_identity_test.cpp runs them.
#include <cstdio>

#include "core/embedded_file.h"
#include "core/executable_identity.h"
#include "core/file_io.h"

#ifndef PRTLAB_PROBE_CODE
#define PRTLAB_PROBE_CODE 1
#endif

namespace prt {
const std::vector<EmbeddedFile>& lesson_builtin_shaders();
}

int main() {
  const std::string id = prt::executable_identity_hash(prt::read_file("/proc/self/exe"));
  const auto& files = prt::lesson_builtin_shaders();
  if (files.empty()) return 1;
  std::printf("%s %d\n%.*s", id.c_str(), PRTLAB_PROBE_CODE, static_cast<int>(files[0].text.size()),
              files[0].text.data());
  return 0;
}
