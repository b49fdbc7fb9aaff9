// Tests of render/shader_compiler.h: include expansion, line mapping of errors, TODO markers.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "core/error.h"
#include "render/shader_compiler.h"

namespace prt::vk {
namespace {

std::string temp_dir() {
  char tmpl[] = "/tmp/prtlab_shader_test_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? d : "/tmp";
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(ShaderCompiler, CompilesAndExpandsIncludesWithDefinesAfterVersion) {
  std::string dir = temp_dir();
  write(dir + "/inc.glsl", "float helper() { return VALUE; }\n");
  write(dir + "/main.vert",
        "#version 450\n#include \"inc.glsl\"\nvoid main() { gl_Position = vec4(helper()); }\n");
  ShaderSource src = load_shader_source(dir + "/main.vert", {}, {{"VALUE", "2.0"}});
  ASSERT_EQ(src.files.size(), 2u);
  // Lines: #version, #define, (include slot), helper, main
  ASSERT_EQ(src.origins.size(), 5u);
  EXPECT_EQ(src.origins[3].file, dir + "/inc.glsl");
  EXPECT_EQ(src.origins[3].line, 1);
  EXPECT_EQ(src.origins[4].line, 3);
  std::vector<uint32_t> spirv = compile_glsl(src, ShaderStage::Vertex);
  ASSERT_GT(spirv.size(), 5u);
  EXPECT_EQ(spirv[0], 0x07230203u);  // SPIR-V magic number
}

TEST(ShaderCompiler, ErrorsPointAtTheIncludedFileAndLine) {
  std::string dir = temp_dir();
  std::string lesson = temp_dir();
  // The error sits on line 3 of the included (lesson) file, which is line 5 of the expansion.
  write(lesson + "/student.glsl", "// a comment\n\nvec3 f() { return undeclared_thing; }\n");
  write(dir + "/main.vert",
        "#version 450\n#include \"student.glsl\"\nvoid main() { gl_Position = vec4(f(), 1); }\n");
  ShaderSource src = load_shader_source(dir + "/main.vert", {lesson}, {{"A", "1"}});
  try {
    compile_glsl(src, ShaderStage::Vertex);
    FAIL() << "expected a compile error";
  } catch (const InputError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find(lesson + "/student.glsl:3: error:"), std::string::npos) << what;
    EXPECT_NE(what.find("undeclared_thing"), std::string::npos) << what;
  }
}

TEST(ShaderCompiler, MissingIncludeNamesTheIncluderLine) {
  std::string dir = temp_dir();
  write(dir + "/main.frag", "#version 450\n\n#include \"nope.glsl\"\nvoid main() {}\n");
  try {
    load_shader_source(dir + "/main.frag", {}, {});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/main.frag:3"), std::string::npos) << e.what();
  }
}

TEST(ShaderCompiler, FindsTodoMarkers) {
  std::string dir = temp_dir();
  write(dir + "/s.glsl",
        "vec3 g() {\n  // TODO(prt_shade_diffuse): not implemented — see docs/handout.md#part-5\n"
        "  return vec3(0.0);\n}\n");
  write(dir + "/main.vert", "#version 450\n#include \"s.glsl\"\nvoid main() {}\n");
  ShaderSource src = load_shader_source(dir + "/main.vert", {}, {});
  ASSERT_EQ(src.todos.size(), 1u);
  EXPECT_EQ(src.todos[0].function, "prt_shade_diffuse");
  EXPECT_EQ(src.todos[0].line, 2);
}

TEST(ShaderCompiler, GlslangLogIsMappedLineByLine) {
  ShaderSource src;
  src.files = {"a.vert"};
  src.origins = {{"a.vert", 1}, {"b.glsl", 7}};
  std::string out = map_glslang_log("ERROR: 0:2: 'x' : undeclared identifier\n", src);
  EXPECT_EQ(out, "b.glsl:7: error: 'x' : undeclared identifier");
}

}  // namespace
}  // namespace prt::vk
