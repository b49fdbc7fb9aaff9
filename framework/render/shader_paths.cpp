#include "render/shader_paths.h"

#include <cstdlib>

namespace prt {

ShaderPaths resolve_shader_paths(const std::string& lesson_dir) {
  ShaderPaths p{PRTLAB_FRAMEWORK_SHADER_DIR, lesson_dir};
  if (const char* f = std::getenv("PRTLAB_FRAMEWORK_SHADER_DIR"); f && *f) p.framework_dir = f;
  if (const char* l = std::getenv("PRTLAB_SHADER_DIR"); l && *l) p.lesson_dir = l;
  return p;
}

}  // namespace prt
