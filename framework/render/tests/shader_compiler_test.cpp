// Tests of render/shader_compiler.h and render/shader_library.h: include expansion through the
// library (the framework's embedded files, then the lesson's directory, then its built-in
// copy), line mapping of errors, TODO markers.
#include "render/shader_compiler.h"

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "render/shader_library.h"

namespace prt::vk {
namespace {

std::string temp_dir() {
  char tmpl[] = "/tmp/prtlab_shader_test_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? d : "/tmp";
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(ShaderCompiler, CompilesAndExpandsIncludesWithDefinesAfterVersion) {
  const std::vector<EmbeddedFile> framework = {
      {"main.vert", "fw/main.vert",
       "#version 450\n#include \"inc.glsl\"\nvoid main() { gl_Position = vec4(helper()); }\n"}};
  std::string dir = temp_dir();
  write(dir + "/inc.glsl", "float helper() { return VALUE; }\n");
  ShaderSource src =
      load_shader_source(ShaderLibrary(dir, {}, framework), "main.vert", {{"VALUE", "2.0"}});
  ASSERT_EQ(src.files.size(), 2u);
  EXPECT_EQ(src.files[0], "fw/main.vert");  // an embedded file is named by its source path
  ASSERT_EQ(src.disk_files.size(), 1u);     // only the lesson's file is polled
  EXPECT_EQ(src.disk_files[0], dir + "/inc.glsl");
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
  const std::vector<EmbeddedFile> framework = {
      {"main.vert", "fw/main.vert",
       "#version 450\n#include \"student.glsl\"\nvoid main() { gl_Position = vec4(f(), 1); }\n"}};
  std::string lesson = temp_dir();
  // The error sits on line 3 of the included (lesson) file, which is line 5 of the expansion.
  write(lesson + "/student.glsl", "// a comment\n\nvec3 f() { return undeclared_thing; }\n");
  ShaderSource src =
      load_shader_source(ShaderLibrary(lesson, {}, framework), "main.vert", {{"A", "1"}});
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
    load_shader_source(ShaderLibrary(dir, {}, {}), "main.frag", {});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/main.frag:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nope.glsl"), std::string::npos) << e.what();
  }
}

TEST(ShaderCompiler, FindsTodoMarkers) {
  std::string dir = temp_dir();
  write(dir + "/s.glsl",
        "vec3 g() {\n  // TODO(prt_shade_diffuse): not implemented — see docs/handout.md#part-5\n"
        "  return vec3(0.0);\n}\n");
  write(dir + "/main.vert", "#version 450\n#include \"s.glsl\"\nvoid main() {}\n");
  ShaderSource src = load_shader_source(ShaderLibrary(dir, {}, {}), "main.vert", {});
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

// ---- the library's lookup order ---------------------------------------------------------------

TEST(ShaderLibrary, FrameworkFilesAreNeverTakenFromTheLessonDirectory) {
  std::string dir = temp_dir();
  write(dir + "/pass.vert", "a student's copy of a framework file");
  const ShaderLibrary lib(dir, {}, {{"pass.vert", "fw/pass.vert", "the framework's"}});
  ASSERT_TRUE(lib.find("pass.vert"));
  EXPECT_EQ(lib.find("pass.vert")->text, "the framework's");
  EXPECT_EQ(lib.find("pass.vert")->disk_path, "");
}

TEST(ShaderLibrary, TheLessonDirectoryWinsOverTheBuiltInCopyPerFile) {
  std::string dir = temp_dir();
  write(dir + "/prt_diffuse.glsl", "edited");
  const std::vector<EmbeddedFile> builtin = {
      {"prt_diffuse.glsl", "assignments/shaders/prt_diffuse.glsl", "as built"},
      {"prt_glossy.glsl", "assignments/shaders/prt_glossy.glsl", "glossy as built"}};
  const ShaderLibrary lib(dir, builtin, {});
  EXPECT_EQ(lib.find("prt_diffuse.glsl")->text, "edited");
  EXPECT_EQ(lib.find("prt_diffuse.glsl")->disk_path, dir + "/prt_diffuse.glsl");
  EXPECT_EQ(lib.find("prt_glossy.glsl")->text, "glossy as built");  // not in the directory
  EXPECT_EQ(lib.lesson_file_origin("prt_glossy.glsl"),
            "assignments/shaders/prt_glossy.glsl (built into the binary)");
  EXPECT_FALSE(lib.find("nothing.glsl"));
  // No directory at all (a binary copied out of its build tree): the built-in copies.
  const ShaderLibrary copied("", builtin, {});
  EXPECT_EQ(copied.find("prt_diffuse.glsl")->text, "as built");
}

TEST(ShaderLibrary, TheFrameworkShadersAreBuiltIn) {
  // Every entry point the passes compile, and what they include, without any file on disk.
  for (const char* name : {"prt_mesh_prt.vert", "prt_mesh_lambert.vert", "prt_mesh_difference.vert",
                           "prt_mesh_glossy.vert", "prt_mesh.frag", "sky.vert", "sky.frag",
                           "prt_mesh_inputs.glsl", "prt_mesh_common.glsl", "prt_glossy_shade.glsl"})
    EXPECT_NE(find_embedded(framework_shaders(), name), nullptr) << name;
  // Lambert and the sky need no lesson file: they compile from the built-in files alone.
  const ShaderLibrary lib;
  EXPECT_NO_THROW(
      compile_glsl(load_shader_source(lib, "prt_mesh_lambert.vert", {}), ShaderStage::Vertex));
  EXPECT_NO_THROW(compile_glsl(load_shader_source(lib, "sky.frag", {}), ShaderStage::Fragment));
}

}  // namespace
}  // namespace prt::vk
