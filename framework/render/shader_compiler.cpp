#include "render/shader_compiler.h"

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include <glslang/Include/glslang_c_interface.h>
#include <glslang/Public/resource_limits_c.h>

#include "core/error.h"
#include "core/todo.h"

namespace prt::vk {
namespace {

constexpr int kMaxIncludeDepth = 16;
constexpr const char* kHandout = "docs/handout.md#part-5";

struct Expander {
  const ShaderLibrary& library;
  ShaderSource& out;
  std::set<std::string> seen;

  void add_line(const std::string& text, const std::string& file, int line) {
    out.text += text;
    out.text += '\n';
    out.origins.push_back({file, line});
  }

  // Expand one file; `defines` (the entry point's) go right after its #version line.
  void expand(const ShaderFile& file, int depth, const std::string& includer, int inc_line,
              const ShaderDefines* defines) {
    if (depth > kMaxIncludeDepth)
      throw InputError(includer + ":" + std::to_string(inc_line), "",
                       "error: includes nested deeper than " + std::to_string(kMaxIncludeDepth));
    const std::string& path = file.origin;
    if (!seen.insert(path).second) return;
    out.files.push_back(path);
    if (!file.disk_path.empty()) out.disk_files.push_back(file.disk_path);
    std::istringstream in(file.text);
    static const std::regex include_re(R"(^\s*#\s*include\s+"([^"]+)\"\s*$)");
    static const std::regex todo_re(R"(TODO\(([A-Za-z_][A-Za-z0-9_]*)\))");
    std::string line;
    int n = 0;
    bool defines_done = defines == nullptr;
    while (std::getline(in, line)) {
      ++n;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::smatch m;
      if (std::regex_search(line, m, todo_re)) {
        static const std::regex see_re(R"(see\s+(\S+))");
        std::smatch d;
        out.todos.push_back(
            {m[1].str(), path, n, std::regex_search(line, d, see_re) ? d[1].str() : std::string()});
      }
      if (std::regex_match(line, m, include_re)) {
        const std::string name = m[1].str();
        const std::optional<ShaderFile> found = library.find(name);
        if (!found)
          throw InputError(
              path + ":" + std::to_string(n), "",
              "error: include \"" + name + "\" not found (searched " + library.searched() + ")");
        add_line("", path, n);  // keep the #include line's slot
        expand(*found, depth + 1, path, n, nullptr);
        continue;
      }
      add_line(line, path, n);
      if (!defines_done && line.find("#version") != std::string::npos) {
        for (const auto& [k, v] : *defines) add_line("#define " + k + " " + v, path, n);
        defines_done = true;
      }
    }
    if (!defines_done)
      throw InputError(path, "",
                       "error: no #version line (the framework inserts defines after it)");
  }
};

std::once_flag g_glslang_init;

}  // namespace

ShaderSource load_shader_source(const ShaderLibrary& library, const std::string& name,
                                const ShaderDefines& defines) {
  const std::optional<ShaderFile> entry = library.find(name);
  if (!entry) throw InputError(name, "", "shader not found (searched " + library.searched() + ")");
  ShaderSource src;
  Expander ex{library, src, {}};
  ex.expand(*entry, 0, "", 0, &defines);
  return src;
}

std::string map_glslang_log(const std::string& log, const ShaderSource& src) {
  // glslang: "ERROR: 0:57: 'x' : undeclared identifier" / "WARNING: 0:3: ..."
  static const std::regex re(R"(^(ERROR|WARNING): (\d+):(\d+): (.*)$)");
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, re)) {
      size_t n = static_cast<size_t>(std::stoul(m[3].str()));
      std::string where = "<shader>";
      if (n >= 1 && n <= src.origins.size())
        where = src.origins[n - 1].file + ":" + std::to_string(src.origins[n - 1].line);
      else if (!src.files.empty())
        where = src.files.front();
      std::string level = m[1].str() == "ERROR" ? "error" : "warning";
      out += where + ": " + level + ": " + m[4].str() + "\n";
    } else if (!line.empty() && line.find("compilation errors") == std::string::npos) {
      out += line + "\n";
    }
  }
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

std::vector<uint32_t> compile_glsl(const ShaderSource& src, ShaderStage stage) {
  std::call_once(g_glslang_init, [] {
    glslang_initialize_process();
    std::atexit([] { glslang_finalize_process(); });
  });
  glslang_input_t input{};
  input.language = GLSLANG_SOURCE_GLSL;
  input.stage = stage == ShaderStage::Vertex    ? GLSLANG_STAGE_VERTEX
                : stage == ShaderStage::Compute ? GLSLANG_STAGE_COMPUTE
                                                : GLSLANG_STAGE_FRAGMENT;
  input.client = GLSLANG_CLIENT_VULKAN;
  input.client_version = GLSLANG_TARGET_VULKAN_1_2;
  input.target_language = GLSLANG_TARGET_SPV;
  input.target_language_version = GLSLANG_TARGET_SPV_1_5;
  input.code = src.text.c_str();
  input.default_version = 450;
  input.default_profile = GLSLANG_NO_PROFILE;
  input.messages =
      static_cast<glslang_messages_t>(GLSLANG_MSG_SPV_RULES_BIT | GLSLANG_MSG_VULKAN_RULES_BIT);
  input.resource = glslang_default_resource();

  const std::string main_file = src.files.empty() ? "<shader>" : src.files.front();
  auto fail = [&](const char* what, const char* log) -> std::vector<uint32_t> {
    std::string mapped = map_glslang_log(log ? log : "", src);
    // The first mapped line starts with "file:line: error: ...": make it the InputError's file.
    auto colon = mapped.find(": ");
    if (colon != std::string::npos && mapped.find('\n') > colon)
      throw InputError(mapped.substr(0, colon), "", mapped.substr(colon + 2));
    throw InputError(main_file, "", std::string(what) + (mapped.empty() ? "" : "\n" + mapped));
  };

  glslang_shader_t* shader = glslang_shader_create(&input);
  struct ShaderGuard {
    glslang_shader_t* s;
    ~ShaderGuard() { glslang_shader_delete(s); }
  } shader_guard{shader};
  if (!glslang_shader_preprocess(shader, &input))
    return fail("error: preprocessing failed", glslang_shader_get_info_log(shader));
  if (!glslang_shader_parse(shader, &input))
    return fail("error: compilation failed", glslang_shader_get_info_log(shader));

  glslang_program_t* program = glslang_program_create();
  struct ProgramGuard {
    glslang_program_t* p;
    ~ProgramGuard() { glslang_program_delete(p); }
  } program_guard{program};
  glslang_program_add_shader(program, shader);
  if (!glslang_program_link(program, GLSLANG_MSG_SPV_RULES_BIT | GLSLANG_MSG_VULKAN_RULES_BIT))
    return fail("error: link failed", glslang_program_get_info_log(program));
  glslang_program_SPIRV_generate(program, input.stage);
  if (const char* msg = glslang_program_SPIRV_get_messages(program); msg && *msg)
    return fail("error: SPIR-V generation failed", msg);
  std::vector<uint32_t> spirv(glslang_program_SPIRV_get_size(program));
  glslang_program_SPIRV_get(program, spirv.data());
  return spirv;
}

void warn_shader_todos(const ShaderSource& src) {
  for (const auto& t : src.todos)
    prt::todo_warning(t.function.c_str(), t.file.c_str(), t.line,
                      t.doc.empty() ? kHandout : t.doc.c_str());
}

}  // namespace prt::vk
