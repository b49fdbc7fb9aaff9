// Tests of what `prtlab render` reads from DIR (render/prt_arrays.h load_render_arrays): the
// diffuse and the glossy arrays of one generation, while a writer publishes new ones. No GPU.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/npy.h"
#include "core/tests/test_dir.h"
#include "glossy/glossy_arrays.h"
#include "glossy/glossy_materials.h"
#include "glossy/glossy_precompute.h"
#include "prtdir/prt_dir.h"
#include "render/prt_arrays.h"
#include "scene/scene.h"

namespace prt {
namespace {

/// A glossy sphere on a diffuse plane at order 0 (K = 1): small arrays, so that a writer
/// publishes many generations a second.
Scene glossy_scene() {
  return parse_scene(nlohmann::json::parse(R"({"envmap": {"procedural": "constant",
    "resolution": 4}, "materials": {"ball": {"type": "glossy", "albedo": 0.5},
    "floor": {"albedo": 0.7}}, "objects": [
      {"primitive": "sphere", "params": {"segments": 7, "rings": 4}, "material": "ball"},
      {"primitive": "plane", "params": {"divisions": 2}, "material": "floor"}],
    "prt": {"order": 0, "modes": ["unshadowed"], "samples": 16}})"),
                     "g.json", "");
}

/// glossy_scene's mesh, its glossy vertices and an empty DIR (`out` in a fresh test folder,
/// removed at the end of the test, a failed one included).
struct GlossyDir {
  explicit GlossyDir(const char* name)
      : mesh(build_scene_mesh(scene)),
        glossy(glossy_vertices(mesh, glossy_material_mask(scene))),
        dir((fresh_test_dir(name) / "out").string()) {}
  ~GlossyDir() { std::filesystem::remove_all(std::filesystem::path(dir).parent_path()); }
  Scene scene = glossy_scene();
  Mesh mesh;
  std::vector<uint32_t> glossy;
  std::string dir;
};

/// Generation i: every value of light.npy, transfer_unshadowed.npy and
/// transfer_glossy_unshadowed.npy is i, so a reader can tell which generation each came from.
std::vector<GenerationFile> generation(double i, size_t vertices,
                                       const std::vector<uint32_t>& glossy) {
  auto array = [](std::string name, std::vector<float> v, std::vector<size_t> shape) {
    return GenerationFile{name,
                          [v, shape](const std::string& p) { write_npy(p, v.data(), shape); }};
  };
  const std::vector<double> light(3, i);
  return {{"light.npy",
           [light](const std::string& p) {
             write_npy(p, light.data(), {1, 3});
           }},
          array("transfer_unshadowed.npy", std::vector<float>(vertices, float(i)), {vertices, 1}),
          {"glossy_vertices.npy",
           [glossy](const std::string& p) { write_npy(p, glossy.data(), {glossy.size()}); }},
          array("transfer_glossy_unshadowed.npy", std::vector<float>(glossy.size(), float(i)),
                {glossy.size(), 1, 1})};
}

// Before: cmd_render read the diffuse pair (load_prt_arrays, one generation) and then the glossy
// arrays (load_glossy_render_arrays, straight from DIR): a publish in between gave the renderer
// light and transfer of generation i and glossy matrices of generation j, without a word.
TEST(RenderArrays, DiffuseAndGlossyComeFromOneGeneration) {
  const GlossyDir t("prtlab_render_arrays");
  const Scene& scene = t.scene;
  const Mesh& mesh = t.mesh;
  const std::vector<uint32_t>& glossy = t.glossy;
  const std::string& dir = t.dir;
  ASSERT_FALSE(glossy.empty());
  publish_generation(dir, generation(0, mesh.vertex_count(), glossy), nlohmann::json::object());
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int i = 1; !stop; ++i)
      publish_generation(dir, generation(i, mesh.vertex_count(), glossy), nlohmann::json::object());
  });
  int reads = 0, mixed = 0, unprotected_mixed = 0, refused = 0;
  std::string refusal;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1500)) {
    try {
      const RenderArrays r = load_render_arrays(dir, "unshadowed", scene, mesh, {}, false);
      ASSERT_FALSE(r.glossy.empty());
      mixed += r.prt.light[0] != r.prt.transfer[0] || r.prt.light[0] != r.glossy.matrices[0];
      ++reads;
      // The two loaders one after the other, as cmd_render called them (not asserted).
      const PrtArrays p = load_prt_arrays(dir, "unshadowed", mesh.vertex_count(), {});
      const GlossyRenderArrays g = load_glossy_render_arrays(dir, "unshadowed", scene, mesh, 1);
      unprotected_mixed += p.light[0] != g.matrices[0];
    } catch (const InputError& e) {
      if (!refused++) refusal = e.what();
    }
  }
  stop = true;
  writer.join();
  EXPECT_GT(reads, 0);
  EXPECT_EQ(mixed, 0) << "of " << reads << " reads";
  EXPECT_EQ(refused, 0) << refusal;
  std::printf("%d reads, %d mixed; the two loaders one after the other: %d mixed\n", reads, mixed,
              unprotected_mixed);
}

// The same race made certain: generation 1 is published right after the diffuse pair of
// generation 0 was read. Before: light and transfer 0, glossy matrices 1. Now the reading sees
// meta.json changed and reads again: everything from generation 1.
TEST(RenderArrays, APublishAfterTheDiffuseReadIsNotMixedIn) {
  const GlossyDir t("prtlab_render_arrays_hook");
  const Scene& scene = t.scene;
  const Mesh& mesh = t.mesh;
  const std::vector<uint32_t>& glossy = t.glossy;
  const std::string& dir = t.dir;
  publish_generation(dir, generation(0, mesh.vertex_count(), glossy), nlohmann::json::object());
  int publishes = 0;
  const RenderArrays r = load_render_arrays(dir, "unshadowed", scene, mesh, {}, false, [&] {
    if (!publishes++)
      publish_generation(dir, generation(1, mesh.vertex_count(), glossy), nlohmann::json::object());
  });
  ASSERT_FALSE(r.glossy.empty());
  EXPECT_EQ(r.prt.light[0], 1.0);
  EXPECT_EQ(r.prt.transfer[0], 1.0f);
  EXPECT_EQ(r.glossy.matrices[0], 1.0f);
}

// The glossy files are verified as the diffuse ones are: a glossy matrix file changed since the
// precompute (its SHA-256 no longer meta.json's) is refused, where it was read unchecked.
TEST(RenderArrays, GlossyFilesAreVerifiedAgainstMetaJson) {
  const GlossyDir t("prtlab_render_arrays_sha");
  const Scene& scene = t.scene;
  const Mesh& mesh = t.mesh;
  const std::vector<uint32_t>& glossy = t.glossy;
  const std::string& dir = t.dir;
  publish_generation(dir, generation(1, mesh.vertex_count(), glossy), nlohmann::json::object());
  const std::vector<float> other(glossy.size(), 2.0f);
  write_npy(dir + "/transfer_glossy_unshadowed.npy", other.data(), {glossy.size(), 1, 1});
  try {
    load_render_arrays(dir, "unshadowed", scene, mesh, {}, false);
    ADD_FAILURE() << "a changed glossy file was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir + "/transfer_glossy_unshadowed.npy") << e.what();
    EXPECT_EQ(e.field(), "sha256") << e.what();
  }
}

// --shading hybrid on a DIR without lights: the empty result with precompute's note (as
// load_hybrid_arrays gives), from the same reading.
TEST(RenderArrays, HybridWithoutLightsGivesTheNote) {
  const GlossyDir t("prtlab_render_arrays_hybrid");
  const Scene& scene = t.scene;
  const Mesh& mesh = t.mesh;
  const std::vector<uint32_t>& glossy = t.glossy;
  const std::string& dir = t.dir;
  nlohmann::json meta = {
      {"stages", {{{"name", "lights"}, {"status", "skipped"}, {"reason", "none bright"}}}}};
  publish_generation(dir, generation(1, mesh.vertex_count(), glossy), meta);
  const RenderArrays r = load_render_arrays(dir, "unshadowed", scene, mesh, {}, true);
  EXPECT_TRUE(r.hybrid.residual.empty());
  EXPECT_EQ(r.hybrid.note, "skipped: none bright");
  EXPECT_EQ(r.hybrid.note, load_hybrid_arrays(dir, 1, {}).note);
}

}  // namespace
}  // namespace prt
