// Tests of precompute/glossy_stage.h and of the scene's glossy material: parsing, the plan (modes,
// vertices, the memory check), and the files written (shapes, index map, nothing when unused).
#include "precompute/glossy_stage.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/npy.h"
#include "core/tests/test_dir.h"
#include "glossy/glossy_precompute.h"

namespace prt {
namespace {
using nlohmann::json;

json scene_json(const std::string& materials) {
  return json::parse(R"({"envmap": {"procedural": "constant", "resolution": 8},
    "materials": )" + materials +
                     R"(,
    "objects": [
      {"primitive": "sphere", "params": {"segments": 8, "rings": 4}, "material": "ball"},
      {"primitive": "plane", "params": {"divisions": 2}, "material": "floor"}],
    "prt": {"order": 2, "modes": ["unshadowed", "interreflected"], "samples": 64}})");
}

TEST(GlossyScene, ParsesGlossyMaterials) {
  const Scene s =
      parse_scene(scene_json(R"({"ball": {"type": "glossy", "albedo": 0.5, "exponent": 32},
                                              "floor": {"albedo": 0.7}})"),
                  "g.json", "");
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "ball");
  EXPECT_EQ(s.materials[0].type, "glossy");
  EXPECT_EQ(s.materials[0].exponent, 32.0);
  EXPECT_EQ(glossy_material_mask(s), (std::vector<bool>{true, false}));
}

TEST(GlossyScene, RejectsBadGlossyFields) {
  const auto fails = [](const std::string& mats, const std::string& field) {
    try {
      parse_scene(scene_json(mats), "g.json", "");
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted " << mats;
  };
  fails(R"({"ball": {"type": "glossy", "exponent": -1}, "floor": {}})", "/materials/ball/exponent");
  fails(R"({"ball": {"type": "glossy", "exponent": 1e6}, "floor": {}})",
        "/materials/ball/exponent");
  fails(R"({"ball": {"exponent": 8}, "floor": {}})", "/materials/ball/exponent");  // diffuse
  fails(R"({"ball": {"type": "shiny"}, "floor": {}})", "/materials/ball/type");
}

TEST(GlossyStage, NoGlossyMaterialMeansNothing) {
  const Scene s = parse_scene(scene_json(R"({"ball": {}, "floor": {}})"), "g.json", "");
  const Mesh mesh = build_scene_mesh(s);
  const GlossyPlan plan = plan_glossy(s, mesh, {});
  EXPECT_TRUE(plan.empty());
  const GlossyStageResult r = run_glossy_stage(mesh, plan, s.prt);
  EXPECT_TRUE(r.matrices.empty());
  EXPECT_TRUE(glossy_files(r).empty());  // nothing is written for the glossy part
}

TEST(GlossyStage, PlansRunsAndWritesTheGlossyVerticesOnly) {
  const Scene s = parse_scene(scene_json(R"({"ball": {"type": "glossy", "albedo": 0.5},
                                              "floor": {"albedo": 0.7}})"),
                              "g.json", "");
  const Mesh mesh = build_scene_mesh(s);
  const GlossyPlan plan = plan_glossy(s, mesh, {});
  // The sphere comes first in the flattened mesh: 2 + 8·3 = 26 vertices, then the plane's 9.
  ASSERT_EQ(plan.vertices.size(), 26u);
  EXPECT_EQ(plan.vertices.front(), 0u);
  EXPECT_EQ(plan.vertices.back(), 25u);
  EXPECT_EQ(plan.modes,
            (std::vector<TransferMode>{TransferMode::Unshadowed, TransferMode::Shadowed}));
  EXPECT_NE(plan.memory_line.find("26 vertices × 9 × 9 × 4 B"), std::string::npos)
      << plan.memory_line;

  const GlossyStageResult r = run_glossy_stage(mesh, plan, s.prt);
  ASSERT_EQ(r.matrices.size(), 2u);
  // The plane cuts the sphere at its equator, so some sphere vertices are shadowed:
  // M_00 = ∫ V cos / 4π can only shrink (float32 rounding aside).
  const auto& un = r.matrices[0].second;
  const auto& sh = r.matrices[1].second;
  for (size_t g = 0; g < plan.vertices.size(); ++g) EXPECT_LE(sh[g * 81], un[g * 81] + 1e-7f);

  const std::filesystem::path dir = fresh_test_dir("prtlab_glossy_stage");
  publish_generation(dir.string(), glossy_files(r), nlohmann::json::object());
  const NpyArray idx = read_npy((dir / "glossy_vertices.npy").string());
  EXPECT_EQ(idx.type, NpyType::U32);
  EXPECT_EQ(idx.shape, (std::vector<size_t>{26}));
  for (const char* mode : {"unshadowed", "shadowed"}) {
    const NpyArray m = read_npy((dir / ("transfer_glossy_" + std::string(mode) + ".npy")).string());
    EXPECT_EQ(m.type, NpyType::F32);
    EXPECT_EQ(m.shape, (std::vector<size_t>{26, 9, 9})) << mode;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "transfer_glossy_interreflected.npy"));
  std::filesystem::remove_all(dir);
}

TEST(GlossyStage, OverridesAndMemoryCheck) {
  const Scene s =
      parse_scene(scene_json(R"({"ball": {"type": "glossy"}, "floor": {}})"), "g.json", "");
  const Mesh mesh = build_scene_mesh(s);
  PrecomputeOptions opt;
  opt.modes = std::vector<TransferMode>{TransferMode::Shadowed};
  opt.order = 4;
  const GlossyPlan plan = plan_glossy(s, mesh, opt);
  EXPECT_EQ(plan.order, 4);
  EXPECT_EQ(plan.modes, (std::vector<TransferMode>{TransferMode::Shadowed}));
  // A mesh over the limit: a 180×180 sphere has 2 + 180·179 = 32,222 vertices; at order 8 that
  // is 32,222 × 26,244 B = 806.5 MiB > 128 MiB; the highest order that fits is 4 (76.8 MiB;
  // order 5 needs 159.3 MiB), and the error names --order (the override).
  const Scene big = parse_scene(json::parse(R"({"envmap": {"procedural": "constant"},
      "materials": {"ball": {"type": "glossy"}},
      "objects": [{"primitive": "sphere", "params": {"segments": 180, "rings": 180}, "material": "ball"}]})"),
                                "big.json", "");
  PrecomputeOptions o8;
  o8.order = 8;
  try {
    plan_glossy(big, build_scene_mesh(big), o8);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "big.json");
    EXPECT_EQ(e.field(), "--order");
    EXPECT_NE(std::string(e.what()).find("order 4: 76.8 MiB"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace prt
