// Tests of the float16 storage of the glossy matrices (docs/glossy.md#float16): the scene key,
// the memory check at the float16 byte count, the files written and read back, and the radiance
// of the shipped glossy scene with float16 vs float32 matrices against a derived rounding bound.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/half.h"
#include "core/npy.h"
#include "core/tests/test_dir.h"
#include "glossy/glossy_arrays.h"
#include "glossy/glossy_memory.h"
#include "glossy/glossy_precompute.h"
#include "glossy/tests/matrix_product.h"
#include "half_bound.h"
#include "precompute/glossy_stage.h"
#include "sampling/pcg32.h"
#include "sampling/sample_set.h"
#include "sh/sh.h"

namespace prt {
namespace {
using nlohmann::json;

/// A glossy sphere of 2 + 7·3 = 23 vertices (odd, so Vg·K² is odd and the GPU copy needs its
/// pad half) on a diffuse plane; `prt_extra` is spliced into "prt".
json scene_json(const std::string& prt_extra) {
  return json::parse(R"({"envmap": {"procedural": "constant", "resolution": 8},
    "materials": {"ball": {"type": "glossy", "albedo": 0.5}, "floor": {"albedo": 0.7}},
    "objects": [
      {"primitive": "sphere", "params": {"segments": 7, "rings": 4}, "material": "ball"},
      {"primitive": "plane", "params": {"divisions": 2}, "material": "floor"}],
    "prt": {"order": 2, "modes": ["unshadowed"], "samples": 64)" +
                     prt_extra + "}}");
}

TEST(GlossyF16, SceneKey) {
  EXPECT_EQ(parse_scene(scene_json(""), "g.json", "").prt.glossy_precision, GlossyPrecision::F32);
  EXPECT_EQ(parse_scene(scene_json(R"(, "glossy_precision": "float32")"), "g.json", "")
                .prt.glossy_precision,
            GlossyPrecision::F32);
  EXPECT_EQ(parse_scene(scene_json(R"(, "glossy_precision": "float16")"), "g.json", "")
                .prt.glossy_precision,
            GlossyPrecision::F16);
  const auto fails = [](const std::string& extra, const std::string& field,
                        const std::string& says) {
    try {
      parse_scene(scene_json(extra), "g.json", "");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "g.json");
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted " << extra;
  };
  fails(R"(, "glossy_precision": "half")", "/prt/glossy_precision", "\"half\"");
  fails(R"(, "glossy_precision": "Float16")", "/prt/glossy_precision",
        "expected float32 or float16");
  fails(R"(, "glossy_precision": 16)", "/prt/glossy_precision", "16");
  fails(R"(, "glossy_precison": "float16")", "/prt/glossy_precison", "");  // a typo is unknown
}

TEST(GlossyF16, MemoryCheckCountsHalves) {
  // 134217728 / (81 · 2) = 828,504.49: the largest float16 order-2 array that fits; in float32
  // it is 262.1 MiB, and the message names the scene key that fixes it.
  EXPECT_NO_THROW(check_glossy_memory(828504, 2, GlossyPrecision::F16, "s.json", "/prt/order"));
  EXPECT_THROW(check_glossy_memory(828505, 2, GlossyPrecision::F16, "s.json", "/prt/order"),
               InputError);
  try {
    check_glossy_memory(828504, 2, GlossyPrecision::F32, "s.json", "/prt/order");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"glossy_precision\": \"float16\""), std::string::npos)
        << e.what();
  }
  // Through the scene: a 180×180 sphere (32,222 vertices) at order 5 needs 32,222 · 1296 · 4 B
  // = 159.3 MiB in float32 (over), 79.65 MiB in float16 (fits; "%.1f" prints 79.7).
  const std::string sphere = R"({"envmap": {"procedural": "constant"},
      "materials": {"ball": {"type": "glossy"}},
      "objects": [{"primitive": "sphere", "params": {"segments": 180, "rings": 180}, "material": "ball"}],
      "prt": {"order": 5)";
  const Scene f32 = parse_scene(json::parse(sphere + "}}"), "big.json", "");
  const Scene f16 =
      parse_scene(json::parse(sphere + R"(, "glossy_precision": "float16"}})"), "big.json", "");
  const Mesh mesh = build_scene_mesh(f32);
  EXPECT_THROW(plan_glossy(f32, mesh, {}), InputError);
  const GlossyPlan plan = plan_glossy(f16, mesh, {});
  EXPECT_EQ(plan.precision, GlossyPrecision::F16);
  EXPECT_NE(plan.memory_line.find("32,222 vertices × 36 × 36 × 2 B (float16) = 79.7 MiB"),
            std::string::npos)
      << plan.memory_line;
}

TEST(GlossyF16, WritesAndReadsHalfFiles) {
  const Scene s = parse_scene(scene_json(R"(, "glossy_precision": "float16")"), "g.json", "");
  const Mesh mesh = build_scene_mesh(s);
  const GlossyPlan plan = plan_glossy(s, mesh, {});
  ASSERT_EQ(plan.vertices.size(), 23u);
  const GlossyStageResult r = run_glossy_stage(mesh, plan, s.prt);
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_NE(r.stages[0].reason.find("float16"), std::string::npos) << r.stages[0].reason;
  const std::filesystem::path dir = fresh_test_dir("prtlab_glossy_f16");
  publish_generation(dir.string(), glossy_files(r), nlohmann::json::object());
  const std::string file = (dir / "transfer_glossy_unshadowed.npy").string();
  const NpyArray a = read_npy(file);
  EXPECT_EQ(a.type, NpyType::F16);
  EXPECT_EQ(a.shape, (std::vector<size_t>{23, 9, 9}));
  EXPECT_EQ(std::filesystem::file_size(file), 128u + 23u * 81u * 2u);  // 128-byte header
  const std::vector<float> stored = a.to_f32(), &computed = r.matrices[0].second;
  ASSERT_EQ(stored.size(), computed.size());
  for (size_t i = 0; i < stored.size(); ++i)  // half rounding, half_bound.h
    ASSERT_LE(std::fabs(double(stored[i]) - computed[i]),
              std::fmax(std::ldexp(std::fabs(double(computed[i])), -11), std::ldexp(1.0, -25)))
        << i;

  // The renderer's loader: widened floats, and the bits with one pad half (23 · 81 is odd).
  const GlossyRenderArrays g = load_glossy_render_arrays(dir.string(), "unshadowed", s, mesh, 9);
  EXPECT_EQ(g.precision, GlossyPrecision::F16);
  EXPECT_EQ(g.matrices, stored);
  ASSERT_EQ(g.half_matrices.size(), 23u * 81u + 1u);
  EXPECT_EQ(g.half_matrices.back(), 0u);
  for (size_t i = 0; i < stored.size(); ++i)
    ASSERT_EQ(half_to_float(g.half_matrices[i]), stored[i]);
  std::filesystem::remove_all(dir);
}

/// The scene's light by the obvious texel sum L_k = Σ_t L(ω_t) Y_k(ω_t) ΔΩ_t, [K, 3].
/// An SH light of the shape real ones have — band l scaled by 1/(l+1), the three channels
/// independent and of mixed sign — drawn from a fixed seed. The rounding bound holds for any
/// light; the framework has no Part 1 of its own to project the scene's envmap with.
std::vector<double> synthetic_light(int order) {
  const int K = sh_count(order);
  std::vector<double> light(static_cast<size_t>(K) * 3);
  Pcg32 rng(20261217, 3);
  for (int l = 0; l <= order; ++l)
    for (int k = sh_index(l, -l); k <= sh_index(l, l); ++k)
      for (int c = 0; c < 3; ++c)
        light[3 * size_t(k) + size_t(c)] = (l == 0 ? 3.0 : 2.0 * rng.next_double() - 1.0) / (l + 1);
  return light;
}

TEST(GlossyF16, RadianceOfTheGlossySceneWithinTheRoundingBound) {
  // assignments/scenes/glossy.json's ball (1,986 vertices), its lobe and camera, a synthetic SH
  // light, orders 2 and 4, 256 samples (the bound holds for any M and light), unshadowed.
  const Scene scene = load_scene("assignments/scenes/glossy.json");
  const Mesh mesh = build_scene_mesh(scene);
  const std::vector<uint32_t> verts = glossy_vertices(mesh, glossy_material_mask(scene));
  ASSERT_EQ(verts.size(), 1986u);
  for (int order : {2, 4}) {
    const int K = sh_count(order);
    const GlossyMatrices m32 =
        compute_glossy_matrices(mesh, verts, make_sample_set(order, 256, 1), nullptr, false);
    const std::vector<float> m16 = test::round_to_half(m32.data);
    const GlossyLobe lobe = scene_lobes(scene, order)[mesh.vertex_material[verts[0]]];
    const std::vector<double> light = synthetic_light(order);
    double max_rel = 0, max_bound_rel = 0, max_diff = 0, bmax = 0;
    int differ = 0;
    std::vector<std::array<double, 3>> rel;  // |B32|, |B16 − B32|, bound
    for (size_t g = 0; g < verts.size(); ++g) {
      const glm::dvec3 n = glm::normalize(glm::dvec3(mesh.normals[verts[g]]));
      const glm::dvec3 view =
          glm::normalize(scene.camera.eye - glm::dvec3(mesh.positions[verts[g]]));
      const float* a = &m32.data[g * K * K];
      const glm::dvec3 b32 =
          glossy_radiance(lobe, test::matrix_product(), a, K, order, light.data(), n, view);
      const glm::dvec3 b16 = glossy_radiance(lobe, test::matrix_product(), &m16[g * K * K], K,
                                             order, light.data(), n, view);
      const glm::dvec3 bound = test::half_rounding_bound(lobe, a, K, order, light.data(), n, view);
      for (int c = 0; c < 3; ++c) {
        // + 1e-14: both sides accumulate ~K² double products of size ≤ 1 (rounding ~1e-16 each).
        EXPECT_LE(std::fabs(b16[c] - b32[c]), bound[c] + 1e-14)
            << "order " << order << " vertex " << g << " channel " << c;
        differ += b16[c] != b32[c];
        max_diff = std::max(max_diff, std::fabs(b16[c] - b32[c]));
        bmax = std::max(bmax, std::fabs(b32[c]));
        rel.push_back({std::fabs(b32[c]), std::fabs(b16[c] - b32[c]), bound[c]});
      }
    }
    for (const auto& [b, d, e] : rel)  // relative where B is not near a zero of the ringing
      if (b >= 0.1 * bmax) {
        max_rel = std::max(max_rel, d / b);
        max_bound_rel = std::max(max_bound_rel, e / b);
      }
    EXPECT_GT(differ, 1000) << order;  // the half path really changes the numbers
    std::printf(
        "glossy.json order %d: max |B16 - B32| = %.3g = %.3g of max B (%.3g); "
        "where B >= max B / 10: max relative %.3g, bound %.3g\n",
        order, max_diff, max_diff / bmax, bmax, max_rel, max_bound_rel);
  }
}

}  // namespace
}  // namespace prt
