// prtlab/render/shader_compiler.h — GLSL → SPIR-V at run time, with errors at the user's line.
//
// Why run time: students edit reference/assignments shaders/prt_diffuse.glsl and the viewer
// reloads it; and Debian 12's libshaderc segfaults against its glslang 12, so we use glslang's
// own C interface (glslang_c_interface.h).
//
// Includes are expanded here, not by glslang (its C interface in glslang 12 has no include
// callback): the entry point and every `#include "name"` are looked up by name in a
// ShaderLibrary (render/shader_library.h: the framework's embedded files, then the lesson's);
// each file is included once (#pragma once semantics). Defines go right after `#version`, which
// only the entry point has (an included file with one is an error of glslang's).
// Every line of the expanded text remembers where it came from, so glslang's
// "ERROR: 0:57: 'x' : undeclared identifier" becomes
//   assignments/shaders/prt_diffuse.glsl:12: error: 'x' : undeclared identifier
// and is thrown as InputError (a student's shader is user input: exit 2).
//
// Student stubs: a line containing "TODO(<function>)" in any loaded file is reported once per
// process through prt::todo_warning (core/todo.h) — see docs/handout.md#part-5.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "render/shader_library.h"

namespace prt::vk {

enum class ShaderStage { Vertex, Fragment, Compute };

struct ShaderSource {
  struct Origin {
    std::string file;
    int line = 0;
  };
  struct Todo {
    std::string function, file;
    int line = 0;
    std::string doc;  ///< the marker's "see <doc>" (docs/glossy.md#…), "" → the Part 5 handout
  };
  std::string text;                     ///< the expanded source glslang compiles
  std::vector<Origin> origins;          ///< origins[i]: where line i+1 of text came from
  std::vector<std::string> files;       ///< every file's origin, the entry point first (messages)
  std::vector<std::string> disk_files;  ///< the files read from disk (hot reload polls them)
  std::vector<Todo> todos;              ///< TODO( markers found, in order
};

using ShaderDefines = std::vector<std::pair<std::string, std::string>>;

/// The entry point `name` from the library, includes expanded, `#define NAME VALUE` lines
/// inserted after its #version. InputError for a missing entry point, an include not found
/// (naming the includer, its line and where it looked), or includes nested deeper than 16.
ShaderSource load_shader_source(const ShaderLibrary& library, const std::string& name,
                                const ShaderDefines& defines);

/// Compile for Vulkan 1.2 / SPIR-V 1.5. InputError with every error mapped to file:line.
std::vector<uint32_t> compile_glsl(const ShaderSource& src, ShaderStage stage);

/// Report the source's TODO markers through prt::todo_warning (once per file and line).
void warn_shader_todos(const ShaderSource& src);

/// Map a glslang info log ("ERROR: 0:N: ...") to "file:line: error: ..." lines.
std::string map_glslang_log(const std::string& log, const ShaderSource& src);

}  // namespace prt::vk
