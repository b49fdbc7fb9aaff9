// Part 1 reference: project_light against closed forms.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "envmap/procedural_envmap.h"
#include "test_helpers.h"
#include "transfer/light.h"

namespace prt {
namespace {

// Constant radiance c: L_00 = ∫ c·Y_00 = 4π·c/√(4π) = 2√π·c, every other coefficient 0. On a
// cube map the sums of bands 1–3 cancel exactly by the cube's symmetry (no harmonic of those
// bands is invariant under the cube's rotations), leaving rounding: 1e-12 absolute for
// 6·16² terms of size ≤ 0.02. Not band 4: Y_40 + √(5/7)·Y_44 is invariant under the cube's
// rotations, so a cube map's texel sum of Y_40 is a quadrature error (~1e-2 at 16²), not 0.
TEST(ProjectLight, ConstantEnvironmentIsOnlyL00) {
  const glm::dvec3 c(1.0, 0.5, 2.0);
  const EnvMap env = test::constant_cubemap(c, 16);
  const std::vector<double> L = compute_light(lesson(), env, 3);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(L[ch], 2 * std::sqrt(std::numbers::pi) * c[ch], 1e-12);
  for (size_t i = 3; i < L.size(); ++i) EXPECT_NEAR(L[i], 0.0, 1e-12) << "k=" << i / 3;
}

// A map that is one basis function Y_j projects to the unit vector e_j, up to the texel
// quadrature error, which for exact texel solid angles falls as res⁻² (a midpoint rule on a
// smooth integrand): ~4e-5 for band 2 at 64². Tolerance 1e-3 at 64² (25× margin over band 2,
// band 3's second derivatives being ~2× larger); the 128² error must be < 1/2.5 of the 64²
// one (second-order convergence gives 1/4; a wrong weight does not converge at all).
TEST(ProjectLight, BasisFunctionMapsProjectToUnitVectors) {
  const int order = 3;
  for (int l = 0; l <= order; ++l)
    for (int m = -l; m <= l; ++m) {
      double err[2] = {0, 0};
      for (int r = 0; r < 2; ++r) {
        const EnvMap env = sh_basis_envmap(r == 0 ? 64 : 128, l, m);
        const std::vector<double> L = compute_light(lesson(), env, order);
        for (int k = 0; k < sh_count(order); ++k)
          err[r] = std::max(err[r], std::abs(L[3 * k] - (k == sh_index(l, m) ? 1.0 : 0.0)));
      }
      EXPECT_LT(err[0], 1e-3) << "l=" << l << " m=" << m;
      // Below ~1e-7 the float32 texel values (rounding 6e-8) dominate: no convergence to see.
      if (err[0] > 1e-6) {
        EXPECT_LT(err[1], err[0] / 2.5) << "l=" << l << " m=" << m;
      }
    }
}

// A small sun: a cap of angular radius δ around direction s with radiance 1. Its zonal
// coefficients about s are z_l = 2π √((2l+1)/4π) ∫_{cos δ}^1 P_l(t) dt, where
// ∫_x^1 P_l = (P_{l−1}(x) − P_{l+1}(x))/(2l+1) for l ≥ 1 and 1 − x for l = 0
// (from (2l+1)P_l = P'_{l+1} − P'_{l−1}); rotated to s: L_lm = √(4π/(2l+1)) z_l Y_lm(s).
// The map is baked with 4×4 supersampling; the error comes from texels on the cap's edge:
// ~2π sin δ / (texel size) ≈ 180 texels at 256², each off by ≤ 1/32 of its 3.7e-5 sr, summing
// like a random walk to ~1.5e-5 sr = 1.6e-4 of the cap's 0.095 sr. Tolerance 2e-3·L_00.
TEST(ProjectLight, SmallSunMatchesRotatedZonalCoefficients) {
  const double delta = 10.0 * std::numbers::pi / 180.0, x = std::cos(delta);
  const glm::dvec3 s = glm::normalize(glm::dvec3(0.3, 0.8, -0.5));
  const int order = 4;
  const EnvMap env = bake_envmap(
      [&](const glm::dvec3& d) { return glm::dot(d, s) >= x ? glm::dvec3(1.0) : glm::dvec3(0.0); },
      EnvLayout::Cubemap, 256, 4, "test:sun");
  const std::vector<double> L = compute_light(lesson(), env, order);
  // Legendre P_0..P_{order+1} at x.
  std::vector<double> P(static_cast<size_t>(order + 2));
  P[0] = 1;
  P[1] = x;
  for (int l = 1; l + 1 <= order + 1; ++l)
    P[l + 1] = ((2 * l + 1) * x * P[l] - l * P[l - 1]) / (l + 1);
  std::vector<double> zonal(static_cast<size_t>(order + 1));
  for (int l = 0; l <= order; ++l) {
    const double integral = l == 0 ? 1 - x : (P[l - 1] - P[l + 1]) / (2 * l + 1);
    zonal[l] = 2 * std::numbers::pi * std::sqrt((2 * l + 1) / (4 * std::numbers::pi)) * integral;
  }
  std::vector<double> expected(static_cast<size_t>(sh_count(order)));
  zonal_rotate(zonal.data(), order, s, expected.data());
  const double tol = 2e-3 * expected[0];
  for (int k = 0; k < sh_count(order); ++k)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(L[3 * k + c], expected[k], tol) << "k=" << k;
}

// Higher orders extend, never change, the lower coefficients (same texels, same sums).
TEST(ProjectLight, OrderOnlyAppendsCoefficients) {
  const EnvMap env = sh_basis_envmap(16, 2, 1);
  const std::vector<double> a = compute_light(lesson(), env, 2),
                            b = compute_light(lesson(), env, 5);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-15);
}

}  // namespace
}  // namespace prt
