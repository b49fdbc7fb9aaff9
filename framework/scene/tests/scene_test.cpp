// Tests for scene parsing (scene_json.cpp), transforms (transform.cpp) and scene building
// (scene_build.cpp). Expected values are derived by hand in the comments, never taken from the
// implementation's output.
// Long on purpose: the three share one fixture (SceneDir: a temp dir per test for the files) and
// the bad-field table (Scene/BadFieldTest, 48 cases); scene.h is their one interface.
#include "scene/scene.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "scene/transform.h"

namespace prt {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Rotations by multiples of 90° are exact up to cos(π/2) ≈ 6e-17 per factor: 1e-12 is ample.
constexpr double kRotTol = 1e-12;

/// A fresh directory per test under the system temp dir, removed afterwards.
class SceneDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("prtlab_scene_test_" + std::string(info->test_suite_name()) +
                                     "_" + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    touch(dir_ / "meshes" / "m.obj");
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void touch(const fs::path& p, const std::string& text = "") { std::ofstream(p) << text; }
  std::string write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    touch(p, text);
    return p.string();
  }

  /// A valid scene that uses every section; tests break one field at a time.
  static json full_scene() {
    return json::parse(R"({
      "name": "full",
      "envmap": { "procedural": "sky", "resolution": 32, "params": { "sun_elevation_deg": 40 } },
      "materials": { "white": { "type": "diffuse", "albedo": 0.8 }, "red": { "albedo": 0.5 } },
      "objects": [
        { "name": "ball", "primitive": "sphere", "params": { "radius": 1 }, "material": "white",
          "transform": { "translate": [0, 1, 0], "rotate_deg": [0, 0, 0], "scale": 1 } },
        { "mesh": "meshes/m.obj", "material": "red" }
      ],
      "prt": { "order": 2, "modes": ["unshadowed", "shadowed", "interreflected"],
               "samples": 256, "bounces": 2, "seed": 7 },
      "camera": { "eye": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 40,
                  "width": 64, "height": 48 },
      "render": { "exposure": 0.5, "light_rotation_deg": [0, 90, 0] }
    })");
  }

  Scene parse(const json& j) { return parse_scene(j, "scene.json", dir_.string()); }

  fs::path dir_;
};

TEST_F(SceneDir, FullSceneParses) {
  Scene s = parse(full_scene());
  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.envmap.procedural, "sky");
  EXPECT_EQ(s.envmap.resolution, 32);
  EXPECT_EQ(s.envmap.params.at("sun_elevation_deg"), 40);
  ASSERT_EQ(s.materials.size(), 2u);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].name, "ball");
  EXPECT_EQ(s.objects[1].name, "object1");
  EXPECT_EQ(s.materials[static_cast<size_t>(s.objects[0].material)].name, "white");
  EXPECT_EQ(s.materials[static_cast<size_t>(s.objects[1].material)].name, "red");
  EXPECT_DOUBLE_EQ(s.materials[static_cast<size_t>(s.objects[1].material)].albedo, 0.5);
  EXPECT_EQ(s.objects[0].params.at("radius"), 1.0);
  EXPECT_EQ(s.objects[0].transform[3][1], 1.0);  // translation column
  EXPECT_EQ(s.prt.modes.size(), 3u);
  EXPECT_TRUE(s.needs_visibility());
  EXPECT_TRUE(s.has_mode(TransferMode::Interreflected));
  EXPECT_EQ(s.prt.samples, 256);
  EXPECT_EQ(s.prt.bounces, 2);
  EXPECT_EQ(s.prt.seed, 7u);
  EXPECT_EQ(s.camera.width, 64);
  EXPECT_EQ(s.camera.height, 48);
  EXPECT_EQ(s.render.exposure, 0.5);
  EXPECT_EQ(s.render.light_rotation_deg.y, 90.0);
}

TEST_F(SceneDir, Defaults) {
  std::string path = write("minimal.json",
                           R"({"envmap": {"procedural": "constant"},
                               "objects": [{"primitive": "sphere"}]})");
  Scene s = load_scene(path);
  EXPECT_EQ(s.name, "minimal");  // the file stem
  EXPECT_EQ(s.path, path);
  EXPECT_EQ(s.envmap.layout, "latlong");
  EXPECT_EQ(s.envmap.resolution, 64);
  EXPECT_FALSE(s.envmap.clamp_invalid);
  ASSERT_EQ(s.materials.size(), 1u);  // the implicit "default" material
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_EQ(s.materials[0].type, "diffuse");
  EXPECT_DOUBLE_EQ(s.materials[0].albedo, 0.8);
  EXPECT_EQ(s.objects[0].material, 0);
  EXPECT_EQ(s.objects[0].name, "object0");
  EXPECT_EQ(s.objects[0].transform, glm::dmat4(1.0));
  EXPECT_EQ(s.prt.order, 2);
  ASSERT_EQ(s.prt.modes.size(), 1u);
  EXPECT_EQ(s.prt.modes[0], TransferMode::Unshadowed);
  EXPECT_FALSE(s.needs_visibility());
  EXPECT_EQ(s.prt.samples, 1024);
  EXPECT_EQ(s.prt.bounces, 1);
  EXPECT_EQ(s.prt.seed, 1u);
  EXPECT_EQ(s.prt.lights, -1);  // "auto" (docs/hybrid.md)
  EXPECT_EQ(s.prt.light_threshold, 0.05);
  EXPECT_EQ(s.camera.eye, glm::dvec3(0, 1, 4));
  EXPECT_EQ(s.camera.fov_deg, 40);
  EXPECT_EQ(s.camera.width, 512);
  EXPECT_EQ(s.render.exposure, 0.0);
}

TEST_F(SceneDir, LightsAutoOrACount) {
  json j = full_scene();
  j["prt"]["lights"] = "auto";
  j["prt"]["light_threshold"] = 0.2;
  EXPECT_EQ(parse(j).prt.lights, -1);
  EXPECT_EQ(parse(j).prt.light_threshold, 0.2);
  j["prt"]["lights"] = 3;
  EXPECT_EQ(parse(j).prt.lights, 3);
}

// JSON's -0 is 0. Before: "seed": -0 was refused with "must be >= 0, got 0" while -0.0 passed.
TEST_F(SceneDir, MinusZeroSeedIsZero) {
  json j = full_scene();
  j["prt"]["seed"] = json::parse("-0");
  EXPECT_EQ(parse(j).prt.seed, 0u);
  j["prt"]["seed"] = json::parse("-0.0");
  EXPECT_EQ(parse(j).prt.seed, 0u);
}

TEST_F(SceneDir, IntegralFloatsAreIntegers) {
  json j = full_scene();
  j["prt"]["samples"] = 1e6;  // JSON "1e6" is a float; the upper limit itself is allowed
  EXPECT_EQ(parse(j).prt.samples, 1000000);
}

struct BadField {
  const char* name;
  const char* pointer_to_set;  ///< where to put the bad value ("" = replace the document)
  const char* bad_value;       ///< JSON text; "DELETE" removes the key
  const char* expected_field;  ///< the JSON pointer the error must name
  const char* expected_text;   ///< a substring of the message
};

const BadField kBadFields[] = {
    {"order_high", "/prt/order", "31", "/prt/order", "must be in 0..30, got 31"},
    {"order_negative", "/prt/order", "-1", "/prt/order", "0..30"},
    {"order_string", "/prt/order", R"("2")", "/prt/order",
     R"(expected an integer, got string "2")"},
    {"order_fraction", "/prt/order", "2.5", "/prt/order", "expected an integer, got number 2.5"},
    {"samples_zero", "/prt/samples", "0", "/prt/samples", "1..1000000"},
    {"samples_high", "/prt/samples", "1000001", "/prt/samples", "got 1000001"},
    {"bounces_high", "/prt/bounces", "65", "/prt/bounces", "0..64"},
    {"seed_negative", "/prt/seed", "-1", "/prt/seed", ">= 0"},
    // Before: "-0" (parsed as the signed integer 0) was quoted as "got 0": the value the user
    // wrote is quoted (a seed of -0 is 0, as -0.0 was: SceneDir.MinusZeroSeedIsZero).
    {"samples_minus_zero", "/prt/samples", "-0", "/prt/samples", "1..1000000, got -0"},
    {"mode_typo", "/prt/modes/1", R"("shadowd")", "/prt/modes/1",
     R"(unknown transfer mode "shadowd")"},
    {"mode_duplicate", "/prt/modes", R"(["shadowed", "unshadowed", "shadowed"])", "/prt/modes/2",
     R"(duplicate transfer mode "shadowed")"},
    {"modes_empty", "/prt/modes", "[]", "/prt/modes", "at least one"},
    {"modes_not_array", "/prt/modes", R"("shadowed")", "/prt/modes", "expected an array"},
    {"prt_unknown_key", "/prt/sampels", "64", "/prt/sampels", R"(unknown key "sampels")"},
    {"lights_five", "/prt/lights", "5", "/prt/lights", "0..4"},
    {"lights_word", "/prt/lights", R"("all")", "/prt/lights",
     R"(expected "auto" or an integer 0..4, got "all")"},
    {"lights_fraction", "/prt/lights", "1.5", "/prt/lights", "expected an integer"},
    {"light_threshold_zero", "/prt/light_threshold", "0", "/prt/light_threshold", "(0, 1]"},
    {"light_threshold_high", "/prt/light_threshold", "1.5", "/prt/light_threshold", "(0, 1]"},
    {"albedo_one", "/materials/white/albedo", "1.0", "/materials/white/albedo", "converge"},
    {"albedo_negative", "/materials/white/albedo", "-0.1", "/materials/white/albedo", "[0, 1)"},
    {"albedo_string", "/materials/white/albedo", R"("abc")", "/materials/white/albedo",
     R"(expected a number, got string "abc")"},
    {"material_type", "/materials/red/type", R"("shiny")", "/materials/red/type", "shiny"},
    {"material_unknown", "/objects/1/material", R"("steel")", "/objects/1/material",
     R"(unknown material "steel")"},
    {"material_not_string", "/objects/0/material", "3", "/objects/0/material",
     "expected a string, got number 3"},
    {"fov_180", "/camera/fov_deg", "180", "/camera/fov_deg", "[0.1, 179]"},
    {"fov_zero", "/camera/fov_deg", "0", "/camera/fov_deg", "[0.1, 179]"},
    // Before: 1e-300 was accepted (> 0) and rendered an infinite projection; 179.99999999 too.
    {"fov_tiny", "/camera/fov_deg", "1e-300", "/camera/fov_deg",
     "must be in [0.1, 179] degrees, got 1e-300"},
    {"fov_below", "/camera/fov_deg", "0.09", "/camera/fov_deg", "[0.1, 179]"},
    {"fov_near_180", "/camera/fov_deg", "179.99999999", "/camera/fov_deg", "[0.1, 179]"},
    {"fov_negative", "/camera/fov_deg", "-40", "/camera/fov_deg", "[0.1, 179]"},
    {"fov_huge", "/camera/fov_deg", "1e300", "/camera/fov_deg", "[0.1, 179]"},
    // Before: any finite angle was accepted (1e300° is some rotation, but no meaningful one).
    {"rotate_huge", "/objects/0/transform/rotate_deg", "[0, 1e300, 0]",
     "/objects/0/transform/rotate_deg/1", "must be within ±360 degrees, got 1e+300"},
    {"light_rotation_huge", "/render/light_rotation_deg", "[0, 0, -361]",
     "/render/light_rotation_deg/2", "±360"},
    {"width_zero", "/camera/width", "0", "/camera/width", "1..8192"},
    {"height_high", "/camera/height", "8193", "/camera/height", "1..8192"},
    {"eye_short", "/camera/eye", "[0, 1]", "/camera/eye", "array of 3 numbers"},
    {"eye_component", "/camera/eye/2", "null", "/camera/eye/2", "expected a number, got null"},
    {"up_parallel", "/camera/up", "[0, 0.25, 1]", "/camera/up", "parallel"},
    {"target_is_eye", "/camera/target", "[0, 1, 4]", "/camera/target", "differ"},
    {"scale_zero", "/objects/0/transform/scale", "0", "/objects/0/transform/scale", "> 0"},
    {"scale_mirror", "/objects/0/transform/scale", "[1, -1, 1]", "/objects/0/transform/scale/1",
     "mirroring"},
    {"scale_bool", "/objects/0/transform/scale", "true", "/objects/0/transform/scale",
     "number or an array"},
    // Before: translate 1e300 failed later as "procedural:sphere: positions[0]: not finite",
    // naming neither the scene nor the field; scale 1e-120 was accepted and collapsed the
    // sphere to a point with every normal the +Y fallback (all transfer rows equal), exit 0.
    {"translate_far", "/objects/0/transform/translate", "[0, 1e300, 0]",
     "/objects/0/transform/translate/1", "must be within ±1e+16, got 1e+300"},
    {"scale_tiny", "/objects/0/transform/scale", "1e-120", "/objects/0/transform/scale",
     "must be in [1e-12, 1e12], got 1e-120"},
    {"scale_huge", "/objects/0/transform/scale", "[1, 1e13, 1]", "/objects/0/transform/scale/1",
     "[1e-12, 1e12]"},
    {"translate_short", "/objects/0/transform/translate", "[1, 2]",
     "/objects/0/transform/translate", "got array of 2 elements"},
    {"transform_unknown", "/objects/0/transform/rotate", "[0, 0, 0]", "/objects/0/transform/rotate",
     "rotate_deg"},
    {"object_both", "/objects/1/primitive", R"("sphere")", "/objects/1", "both"},
    {"object_neither", "/objects/0/primitive", "DELETE", "/objects/0", "needs"},
    {"mesh_missing", "/objects/1/mesh", R"("meshes/nope.glb")", "/objects/1/mesh", "not found"},
    {"mesh_params", "/objects/1/params", R"({"radius": 1})", "/objects/1/params", "primitive"},
    {"param_string", "/objects/0/params/radius", R"("big")", "/objects/0/params/radius",
     "expected a number"},
    {"objects_empty", "/objects", "[]", "/objects", "at least one"},
    {"objects_missing", "/objects", "DELETE", "/objects", "missing"},
    {"envmap_missing", "/envmap", "DELETE", "/envmap", "missing"},
    {"envmap_two_sources", "/envmap/file", R"("meshes/m.obj")", "/envmap", "exactly one"},
    {"envmap_layout_procedural", "/envmap/layout", R"("latlong")", "/envmap/layout",
     "only applies"},
    {"envmap_faces_five", "/envmap", R"({"faces": ["a", "b", "c", "d", "e"]})", "/envmap/faces",
     "6 file paths"},
    {"envmap_resolution", "/envmap/resolution", "0", "/envmap/resolution", "1..4096"},
    {"exposure_string", "/render/exposure", R"("bright")", "/render/exposure", "expected a number"},
    {"top_unknown", "/objets", "[]", "/objets", R"(unknown key "objets")"},
    {"root_array", "", "[]", "", "expected an object, got array"},
};

class BadFieldTest : public SceneDir, public ::testing::WithParamInterface<BadField> {};

TEST_P(BadFieldTest, NamesThePointer) {
  const BadField& c = GetParam();
  json j = full_scene();
  std::string ptr = c.pointer_to_set;
  if (std::string(c.bad_value) == "DELETE") {
    json::json_pointer p(ptr);
    j.at(p.parent_pointer()).erase(p.back());
  } else if (ptr.empty()) {
    j = json::parse(c.bad_value);
  } else {
    j[json::json_pointer(ptr)] = json::parse(c.bad_value);
  }
  try {
    parse(j);
    FAIL() << c.name << ": expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "scene.json");
    EXPECT_EQ(e.field(), c.expected_field) << e.what();
    EXPECT_NE(e.reason().find(c.expected_text), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << c.expected_text;
  }
}

INSTANTIATE_TEST_SUITE_P(Scene, BadFieldTest, ::testing::ValuesIn(kBadFields),
                         [](const auto& info) { return std::string(info.param.name); });

TEST_F(SceneDir, PointerEscapesMaterialNames) {
  json j = full_scene();
  j["materials"]["a/b~c"] = json{{"albedo", 2}};  // RFC 6901: '~' → "~0", '/' → "~1"
  try {
    parse(j);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/materials/a~1b~0c/albedo");
  }
}

TEST_F(SceneDir, NotJsonGivesLineAndColumn) {
  // The stray '}' after the trailing comma is the 3rd character of line 4.
  std::string path = write("bad.json", "{\n  \"prt\": {\n    \"order\": 2,\n  }\n}\n");
  try {
    load_scene(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "line 4, column 3") << e.what();
    EXPECT_NE(e.reason().find("not valid JSON"), std::string::npos);
  }
  EXPECT_THROW(load_scene(write("empty.json", "")), InputError);
  EXPECT_THROW(load_scene((dir_ / "does_not_exist.json").string()), InputError);
}

// Issue 12: "albedo": 1e400 was "internal error: number overflow parsing '1e400'" (exit 3),
// naming neither file nor field.
TEST_F(SceneDir, NumberOverflowNamesFileAndField) {
  std::string text = full_scene().dump(1);
  const std::string from = "\"albedo\": 0.5";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"albedo\": 1e400");
  const std::string path = write("overflow.json", text);
  try {
    load_scene(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "/materials/red/albedo");
    EXPECT_EQ(e.reason(), "number 1e400 is out of range (it overflows a double)");
  }
}

// Deep nesting is refused before parsing (core/json_parse.h); a FIFO or directory named as
// the mesh is not "file not found" but says what it is.
TEST_F(SceneDir, DeepNestingAndNonRegularReferences) {
  const std::string deep =
      write("deep.json", "{\"name\": " + std::string(20000, '[') + std::string(20000, ']') + "}");
  try {
    load_scene(deep);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "line 1, column 265");  // the 256th "[" after 9 characters
    EXPECT_NE(e.reason().find("nested deeper than 256"), std::string::npos);
  }
  fs::remove(dir_ / "meshes" / "m.obj");
  ASSERT_EQ(::mkfifo((dir_ / "meshes" / "m.obj").c_str(), 0600), 0);
  try {
    parse(full_scene());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/objects/1/mesh");
    EXPECT_NE(e.reason().find("a FIFO, socket or device, not a regular file"), std::string::npos)
        << e.reason();
  }
}

TEST_F(SceneDir, RelativePathsResolveAgainstTheSceneDir) {
  fs::create_directories(dir_ / "scenes");
  std::string path = write("scenes/s.json", R"({
      "envmap": {"faces": ["../meshes/m.obj", "../meshes/m.obj", "../meshes/m.obj",
                           "../meshes/m.obj", "../meshes/m.obj", "../meshes/m.obj"]},
      "objects": [{"mesh": "../meshes/m.obj"}, {"mesh": ")" +
                                                (dir_ / "meshes" / "m.obj").string() + R"("}]})");
  Scene s = load_scene(path);
  const std::string expected = (dir_ / "meshes" / "m.obj").lexically_normal().string();
  EXPECT_EQ(s.objects[0].mesh, expected);  // "scenes/../meshes/m.obj" normalised
  EXPECT_EQ(s.objects[1].mesh, expected);  // absolute paths are kept
  ASSERT_EQ(s.envmap.faces.size(), 6u);
  EXPECT_EQ(s.envmap.faces[5], expected);

  // The same file loaded through a relative path from another cwd resolves the same way.
  const fs::path old = fs::current_path();
  fs::current_path(dir_);
  Scene r = load_scene("scenes/s.json");
  fs::current_path(old);
  EXPECT_EQ(r.objects[0].mesh, "meshes/m.obj");
}

TEST(Transform, EulerOrderIsRzRyRx) {
  // [90, 90, 0]: first about X (+Y → +Z), then about Y (+Z → +X). The opposite order would
  // leave +Y on +Y after the Y turn and then send it to +Z.
  glm::dvec3 v = rotation_xyz_deg({90, 90, 0}) * glm::dvec3(0, 1, 0);
  EXPECT_NEAR(v.x, 1, kRotTol);
  EXPECT_NEAR(v.y, 0, kRotTol);
  EXPECT_NEAR(v.z, 0, kRotTol);
  // Right-handed: +90° about Z takes +X to +Y; about Y takes +Z to +X; about X takes +Y to +Z.
  glm::dvec3 z = rotation_xyz_deg({0, 0, 90}) * glm::dvec3(1, 0, 0);
  EXPECT_NEAR(z.y, 1, kRotTol);
  glm::dvec3 y = rotation_xyz_deg({0, 90, 0}) * glm::dvec3(0, 0, 1);
  EXPECT_NEAR(y.x, 1, kRotTol);
  glm::dvec3 x = rotation_xyz_deg({90, 0, 0}) * glm::dvec3(0, 1, 0);
  EXPECT_NEAR(x.z, 1, kRotTol);
}

TEST(Transform, ScaleThenRotateThenTranslate) {
  // (1,0,0) · scale 2 → (2,0,0); Rz(90°) → (0,2,0); + (0,0,5) → (0,2,5).
  glm::dmat4 m = make_transform({0, 0, 5}, {0, 0, 90}, glm::dvec3(2.0));
  glm::dvec4 p = m * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(p.x, 0, kRotTol);
  EXPECT_NEAR(p.y, 2, kRotTol);
  EXPECT_NEAR(p.z, 5, kRotTol);
}

TEST(Transform, NormalsByInverseTranspose) {
  // The triangle (1,0,0), (0,1,0), (0,0,1) lies in x + y + z = 1, normal (1,1,1)/√3.
  // Scaling y by 2 moves it to x + y/2 + z = 1, whose normal is (1, 1/2, 1)/1.5. Multiplying the
  // normal by the matrix itself would give (1, 2, 1)/√6 instead.
  Mesh mesh;
  mesh.positions = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const glm::vec3 n = glm::normalize(glm::vec3(1, 1, 1));
  mesh.normals = {n, n, n};
  mesh.indices = {0, 1, 2};
  transform_mesh(mesh, make_transform({0, 0, 0}, {0, 0, 0}, {1, 2, 1}));
  // float32 storage: 1e-6 covers the rounding of unit vectors (~6e-8 per component).
  EXPECT_NEAR(mesh.positions[1].y, 2.0f, 1e-6);
  for (const auto& t : mesh.normals) {
    EXPECT_NEAR(t.x, 1 / 1.5, 1e-6);
    EXPECT_NEAR(t.y, 0.5 / 1.5, 1e-6);
    EXPECT_NEAR(t.z, 1 / 1.5, 1e-6);
  }
}

// A key given twice: nlohmann keeps the last value, so "samples": 16 … "samples": 4096 ran
// 4096 samples and a second "objects" array replaced the first, both with exit 0 and no word.
// A key, name or path of a million characters was echoed whole in the message, twice when it
// was also the pointer (2 MB for an unknown key). Runs past 512 characters are cut to 64 and
// their length (core/error.cpp); names of ordinary length are quoted whole.
TEST_F(SceneDir, MillionCharacterNamesAreShortenedInMessages) {
  const std::string big(1000000, 'k'), accent = std::string(63, 'a') + "\xc3\xa9" + big;
  for (
      const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
          {R"({"envmap": {"procedural": "sky"}, "objects": [{"primitive": "sphere"}], ")" + big +
               R"(": 1})",
           "/" + big.substr(0, 64) + "… (1000001 characters)"},
          {R"({"envmap": {"procedural": "sky"}, "objects": [{"primitive": "sphere", "material": ")" +
               accent + R"("}]})",
           "/objects/0/material"},
          {R"({"envmap": {"procedural": "sky"}, "objects": [{"mesh": ")" + big + R"(.obj"}]})",
           "/objects/0/mesh"}}) {
    try {
      load_scene(write("long.json", text));
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field().substr(0, 40), field.substr(0, 40));
      EXPECT_LT(std::string(e.what()).size(), 1000u) << std::string(e.what()).substr(0, 300);
      EXPECT_NE(e.reason().find(" characters)"), std::string::npos) << e.reason().substr(0, 300);
      EXPECT_TRUE(nlohmann::json(e.reason()).dump().size() > 0);  // cut at a UTF-8 boundary
    }
  }
  try {
    load_scene(write("short.json", R"({"envmap": {"procedural": "sky"}, "objects": [{"primitive":
        "sphere"}], "colour": 1})"));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/colour");
    EXPECT_NE(e.reason().find("unknown key \"colour\""), std::string::npos) << e.reason();
  }
}

TEST_F(SceneDir, DuplicateKeysNameTheSecondOne) {
  auto refused = [&](const std::string& text, const std::string& field) {
    const std::string path = write("dup.json", text);
    try {
      load_scene(path);
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(e.reason().find("duplicate key"), std::string::npos) << e.what();
    }
  };
  const std::string env = R"("envmap": {"procedural": "constant"})";
  const std::string obj = R"("objects": [{"primitive": "sphere"}])";
  refused("{" + env + ", " + obj + R"(, "prt": {"samples": 16, "order": 1, "samples": 64}})",
          "/prt/samples");
  refused("{" + env + ", " + obj + ", " + obj + "}", "/objects");
  refused("{" + env + R"(, "objects": [{"primitive": "box"}, {"primitive": "sphere",
          "params": {"radius": 1, "radius": 2}}]})",
          "/objects/1/params/radius");
  refused(R"({"materials": {"a~/b": {"albedo": 0.1, "albedo": 0.2}}, )" + env + ", " + obj + "}",
          "/materials/a~0~1b/albedo");
  // The same key in two different objects is no duplicate.
  EXPECT_NO_THROW(load_scene(write("ok.json", "{" + env + R"(, "objects": [{"primitive": "box",
      "params": {"size": 1}}, {"primitive": "plane", "params": {"size": 1}}]})")));
}

TEST(SceneBuild, TranslatedSphereBounds) {
  // A UV sphere of radius 0.5 (make_primitive "sphere") moved to (3, -2, 1) and scaled by 2:
  // radius 1 in world space. Its vertices lie on the sphere and include both poles (±Y), so the
  // bounds are [c − 1, c + 1] in y exactly and within 1 − cos(π/segments) of it in x and z
  // (segments = 16 → 0.0193; we allow 0.02).
  json j = json::parse(R"({
      "envmap": {"procedural": "constant"},
      "materials": {"a": {"albedo": 0.3}, "b": {"albedo": 0.6}},
      "objects": [
        {"primitive": "sphere", "params": {"radius": 0.5, "segments": 16, "rings": 8},
         "material": "b",
         "transform": {"translate": [3, -2, 1], "rotate_deg": [0, 0, 0], "scale": 2}},
        {"primitive": "plane", "params": {"size": 2, "divisions": 1}, "material": "a"}
      ]})");
  Scene s = parse_scene(j, "t.json", "");
  Mesh sphere = build_object_mesh(s, 0);
  Bounds b = sphere.bounds();
  // float32 positions: 1e-6 relative covers rounding of values of magnitude ≤ 4.
  constexpr double kPosTol = 4e-6;
  EXPECT_NEAR(b.lo.y, -3.0, kPosTol);
  EXPECT_NEAR(b.hi.y, -1.0, kPosTol);
  EXPECT_LE(b.hi.x, 4.0 + kPosTol);
  EXPECT_GE(b.hi.x, 4.0 - 0.02);
  EXPECT_GE(b.lo.x, 2.0 - kPosTol);
  EXPECT_LE(b.lo.x, 2.0 + 0.02);
  EXPECT_GE(b.lo.z, 0.0 - kPosTol);
  EXPECT_LE(b.hi.z, 2.0 + kPosTol);
  // Every normal is unit and points away from the translated centre.
  for (size_t i = 0; i < sphere.positions.size(); ++i) {
    glm::dvec3 d = glm::normalize(glm::dvec3(sphere.positions[i]) - glm::dvec3(3, -2, 1));
    EXPECT_NEAR(glm::length(glm::dvec3(sphere.normals[i])), 1.0, 1e-6);
    EXPECT_GT(glm::dot(d, glm::dvec3(sphere.normals[i])), 0.999);
  }

  Mesh all = build_scene_mesh(s);
  // Materials are sorted by name: "a" = 0, "b" = 1. The sphere comes first, then the plane.
  ASSERT_EQ(all.vertex_count(), sphere.vertex_count() + 4);  // a 1×1 plane has 2×2 vertices
  EXPECT_EQ(all.vertex_material.front(), 1u);
  EXPECT_EQ(all.vertex_material.back(), 0u);
  EXPECT_EQ(all.triangle_count(), sphere.triangle_count() + 2);
}

// A scene of many small objects: Mesh::append reserved the exact new size, so each object
// copied every index before it (quadratic): 1,000 spheres took 55 s in `prtlab info`, 2,000
// took 351 s. 1,500 spheres of 561 vertices are well under a second now.
TEST(SceneBuild, ManyObjectsBuildInLinearTime) {
  json j = {{"envmap", {{"procedural", "sky"}}}, {"objects", json::array()}};
  for (int i = 0; i < 1500; ++i)
    j["objects"].push_back(
        {{"primitive", "sphere"}, {"params", {{"segments", 32}, {"rings", 16}}}});
  const Scene s = parse_scene(j, "many.json", "");
  const auto t0 = std::chrono::steady_clock::now();
  const Mesh all = build_scene_mesh(s);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(all.vertex_count(), 1500 * build_object_mesh(s, 0).vertex_count());
  EXPECT_LT(seconds, 10.0);  // linear: ~0.2 s here; quadratic: minutes
}

// Coordinates pushed past ±1e16 by the transform (each part within its own bound): the scene's
// transform is named. Before: "procedural:sphere: positions[0]: … exceeds 1e+16", no scene.
TEST(SceneBuild, TransformedCoordinatesBeyondTheLimitNameTheTransform) {
  json j = json::parse(R"({"envmap": {"procedural": "constant"},
      "objects": [{"primitive": "box"}, {"primitive": "sphere", "params": {"radius": 1e5},
                   "transform": {"scale": 1e12}}]})");  // 1e5 · 1e12 = 1e17
  const Scene s = parse_scene(j, "t.json", "");
  try {
    build_scene_mesh(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t.json");
    EXPECT_EQ(e.field(), "/objects/1/transform") << e.what();
    EXPECT_NE(e.reason().find("primitive sphere to coordinate 1e+17"), std::string::npos)
        << e.what();
  }
}

TEST(SceneBuild, PrimitiveErrorsNameTheSceneField) {
  json j = json::parse(R"({"envmap": {"procedural": "constant"},
      "objects": [{"primitive": "sphere"}, {"primitive": "sphere", "params": {"radius": -1}}]})");
  Scene s = parse_scene(j, "t.json", "");
  try {
    build_scene_mesh(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t.json");
    EXPECT_EQ(e.field(), "/objects/1/params/radius") << e.what();
  }
  j["objects"][1] = json{{"primitive", "sphear"}};
  try {
    build_scene_mesh(parse_scene(j, "t.json", ""));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/objects/1/primitive") << e.what();
  }
}

}  // namespace
}  // namespace prt
