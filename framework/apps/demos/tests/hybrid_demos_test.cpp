// The hybrid lecture demos end to end (apps/demos/hybrid_demos.h) on the synthetic sun scene:
// a repository root holding only assignments/scenes/default.json, so bunny_city is absent and
// the demos say so. With the reference lesson (the transfer and light are its parts).
// Checks: the files the gallery links exist; the captions name the synthetic scene; the numbers
// are sane — the hybrid (k = 1) is closer to the truth than PRT alone (on this scene the sun
// holds most of the energy: PRT alone smears its shadow), adding the sun lowers the error, and
// with the renderer there is one well-formed frame time per k. How the frame time grows with k
// is a figure of the demo, not an assertion: since the taps are paid only near each light's
// shadow and the maps are drawn once, a light costs a few ms on a 40 ms frame, less than the
// noise of a loaded machine (CI stop 22 measured k = 1..4: 41 43 44 37 ms), and the brief keeps
// timings in benchmarks.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/demos/lecture_demos.h"
#include "core/tests/test_dir.h"
#include "transfer/lesson_table.h"

namespace prt {
namespace {

namespace fs = std::filesystem;

/// A root with the default scene only (the test runs in the source directory).
fs::path synthetic_root() {
  const fs::path root = fresh_test_dir("prtlab_hybrid_demos_root");
  fs::create_directories(root / "assignments" / "scenes");
  fs::copy_file("assignments/scenes/default.json", root / "assignments/scenes/default.json");
  return root;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

TEST(HybridDemos, OneShadowFromTheBrightestLightBeatsPrtAlone) {
  const fs::path root = synthetic_root(), out = root / "out";
  const DemoResult r = run_lecture_demo("hybrid-shadow", out.string(), parts_lesson(), root);
  for (const auto& f : r.images) EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_EQ(r.images.size(), 3u);
  EXPECT_NE(r.caption.find("synthetic"), std::string::npos) << r.caption;
  const nlohmann::json j = read_json(out / "hybrid-shadow.json");
  std::printf("%s\n", r.caption.c_str());
  EXPECT_FALSE(j["real_scene"].get<bool>());
  EXPECT_EQ(j["lights"].get<int>(), 1);
  EXPECT_LT(j["error_hybrid"].get<double>(), j["error_prt"].get<double>());
  if (j.contains("error_hybrid_gpu_interior")) {  // the shadow-mapped frame, too
    EXPECT_LT(j["error_hybrid_gpu_interior"].get<double>(),
              j["error_prt_gpu_interior"].get<double>());
  }
}

TEST(HybridDemos, ShadowMapCostWritesItsPlotErrorsAndOneFrameTimePerLightCount) {
  const fs::path root = synthetic_root(), out = root / "out";
  const DemoResult r = run_lecture_demo("shadow-map-cost", out.string(), parts_lesson(), root);
  ASSERT_EQ(r.images.size(), 1u);
  EXPECT_TRUE(fs::exists(out / r.images[0]));
  std::ifstream svg(out / "cost_vs_lights.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), {});
  EXPECT_NE(text.find("<svg"), std::string::npos);
  std::printf("%s\n", r.caption.c_str());
  const nlohmann::json j = read_json(out / "shadow-map-cost.json");
  const auto err = j["error_hybrid"].get<std::vector<double>>();
  ASSERT_EQ(err.size(), 5u);
  EXPECT_NEAR(err[0], j["error_prt"].get<double>(), 1e-9);  // k = 0 is PRT alone
  EXPECT_LT(err[1], err[0]);                                // the sun's shadow, kept sharp
  if (j["frame_ms_hybrid"].is_array()) {
    const auto ms = j["frame_ms_hybrid"].get<std::vector<double>>();
    ASSERT_EQ(ms.size(), 5u);
    for (double m : ms) EXPECT_TRUE(std::isfinite(m) && m > 0) << m;
    const double prt = j["frame_ms_prt"].get<double>();
    EXPECT_TRUE(std::isfinite(prt) && prt > 0) << prt;
  }
}

}  // namespace
}  // namespace prt
