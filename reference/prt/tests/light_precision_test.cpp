// The reference's Part 1 on stiff inputs (a 1e6 dynamic range, one texel per face, a 4k
// lat-long map) and its instructor-only accumulation variants (reference/instructor/): double
// accumulation is accurate to 1e-11, float measurably worse. Moved here from the framework's
// stability suite, which no longer holds a projection of its own.
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/analytic_envmap.h"
#include "analysis/error_metrics.h"
#include "analysis/sh_projection.h"
#include "envmap/procedural_envmap.h"
#include "sh/sh.h"
#include "transfer/lesson_table.h"

namespace prt {
namespace {

const Lesson& lesson() {
  static const Lesson l = parts_lesson();
  return l;
}

std::vector<double> project(const std::function<void(const EnvMap&, int, double*)>& fn,
                            const EnvMap& env, int order) {
  std::vector<double> out(static_cast<size_t>(sh_count(order)) * 3, 0.0);
  fn(env, order, out.data());
  return out;
}

TEST(DynamicRange, DoubleAccumulationStaysAccurateFloatDrifts) {
  // Sky of radiance 1 plus a 4×4-texel sun of 1e6 on a 256² cubemap (393k texels): the
  // reference is a Kahan long-double sum. Double: each addition loses ≤ 2⁻⁵³ relative of the
  // running sum, so the total error ≲ n·eps ≈ 4e-11 worst case (√n·eps typical): bound 1e-11.
  constexpr int res = 256;
  std::array<std::vector<float>, 6> faces;
  for (auto& f : faces) f.assign(static_cast<size_t>(res) * res * 3, 1.0f);
  for (int y = 80; y < 84; ++y)
    for (int x = 120; x < 124; ++x)
      for (int c = 0; c < 3; ++c) faces[2][(static_cast<size_t>(y) * res + x) * 3 + c] = 1e6f;
  const EnvMap env = EnvMap::cubemap(res, faces, "test:sun");
  const auto ref = project(lesson().project_light_exact, env, 2);
  const auto d = project(lesson().project_light, env, 2);
  const auto f = project(lesson().project_light_float32, env, 2);
  const double ed = relative_rms_error(d, ref), ef = relative_rms_error(f, ref);
  std::printf(
      "[stability] 1e6 dynamic range, %zu texels: float accumulation error %.2e, double %.2e\n",
      env.texel_count(), ef, ed);
  RecordProperty("float_error", std::to_string(ef));
  EXPECT_LT(ed, 1e-11);
  EXPECT_GT(ef, 10 * ed);  // float is measurably worse (reported, not bounded)
}

TEST(Envmaps, OneTexelFaceAndOrderZero) {
  // Six texels of solid angle 4π/6 each: a constant map projects to L00 = √(4π) exactly.
  const EnvMap one = make_procedural_envmap("constant", 1, {});
  ASSERT_EQ(one.texel_count(), 6u);
  const auto L = project(lesson().project_light, one, 0);
  EXPECT_NEAR(L[0], std::sqrt(4 * std::numbers::pi), 1e-13);
  const auto sky = project(lesson().project_light, make_procedural_envmap("sky", 1, {}), 4);
  for (double v : sky) ASSERT_TRUE(std::isfinite(v));
}

TEST(Envmaps, LargeLatLong4k) {
  // 4096×2048 (8.4M texels), constant: band weights sum to 4π (texel_weights.h), so L00 = √(4π)
  // up to summation rounding (~1e-12 in double over blocks); band 1 vanishes by symmetry.
  const int W = 4096, H = 2048;
  const EnvMap big =
      EnvMap::latlong(W, H, std::vector<float>(static_cast<size_t>(W) * H * 3, 1.0f), "test:4k");
  const auto L = project(lesson().project_light, big, 1);
  EXPECT_NEAR(L[0], std::sqrt(4 * std::numbers::pi), 1e-10);
  for (int k = 1; k < 4; ++k) EXPECT_NEAR(L[k * 3], 0.0, 1e-10);
}

TEST(Quadrature, AnalyticLightsMatchFineQuadrature) {
  // The reference's texel quadrature at 256² per face is accurate to ~1e-5 relative (N⁻² from ~1
  // at N = 1): tolerance 1e-4 relative to |L00| against the closed forms (analytic_envmap.h).
  const BandLimitedLight bl;
  const VmfLight vmf;
  for (int which = 0; which < 2; ++which) {
    const RadianceFn fn = which == 0 ? bl.radiance() : vmf.radiance();
    const auto exact = which == 0 ? bl.coeffs(4) : vmf.coeffs(4);
    const EnvMap env = sample_envmap_at_centres(fn, EnvLayout::Cubemap, 256, "t");
    const auto got = project(lesson().project_light, env, 4);
    for (int k = 0; k < sh_count(4); ++k)
      EXPECT_NEAR(got[k * 3], exact[k], 1e-4 * exact[0]) << which << " k=" << k;
  }
}

TEST(Quadrature, ConvergesAsNMinus2) {
  // Midpoint rule with exact cell weights on a smooth integrand: error ~ C h², h ∝ 1/N.
  const BandLimitedLight bl;
  std::vector<double> x, y;
  for (int r : {8, 16, 32, 64}) {
    const auto c = project(lesson().project_light,
                           sample_envmap_at_centres(bl.radiance(), EnvLayout::Cubemap, r, "t"), 2);
    std::vector<double> c0(9);
    for (int k = 0; k < 9; ++k) c0[k] = c[k * 3];
    x.push_back(r), y.push_back(relative_rms_error(c0, bl.coeffs(2)));
  }
  EXPECT_NEAR(fit_power_law(x, y).slope, -2.0, 0.15);
}

TEST(Quadrature, ShBasisMapsProjectToUnitVectors) {
  // Σ Y_k(ω_i) Y_k'(ω_i) ΔΩ_i → δ_kk' with error O(N⁻²) for exact weights: at N = 32, band ≤ 2,
  // below 2e-3 (4e-5 at N = 64 for band 2).
  const int n = 32, lmax = 2;
  for (int l = 0; l <= lmax; ++l)
    for (int m = -l; m <= l; ++m) {
      const auto proj = project(lesson().project_light, sh_basis_envmap(n, l, m), lmax);
      for (int k = 0; k < sh_count(lmax); ++k)
        EXPECT_NEAR(proj[static_cast<size_t>(k) * 3], k == sh_index(l, m) ? 1.0 : 0.0, 2e-3)
            << "l=" << l << " m=" << m << " k=" << k;
    }
}

}  // namespace
}  // namespace prt
