// Whole-path tests on meshes (glossy_precompute.h + glossy_transfer.h): a glossy sphere under a
// single-coefficient light against the Funk–Hecke series and a 2-D quadrature, convex =
// unshadowed, and a shadowed floor vertex against a brute-force texel integral.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "envmap/procedural_envmap.h"
#include "glossy/glossy_precompute.h"
#include "glossy/glossy_transfer.h"
#include "glossy/tests/matrix_product.h"
#include "mesh/procedural_mesh.h"
#include "sampling/sample_set.h"
#include "sampling/sphere_sampling.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"

namespace prt {
namespace {

constexpr int kSeeds = 16;       // fixed seeds 101…116
constexpr double kSigmas = 5.0;  // stochastic tolerances: 5 standard errors of the mean

/// ∫_{n·ω>0} G(R·ω) (n·ω) dω by a product midpoint rule in (u = n·ω, φ) about n, fine enough
/// (2000 × 2000) that its error, O(h) at the lobe's kink R·ω = 0 times the kink's small
/// measure, is < 1e-6 relative (checked at R = n against the exact ρ).
double hemisphere_lobe_integral(double rho, double s, const glm::dvec3& n, const glm::dvec3& R) {
  glm::dvec3 t, b;
  orthonormal_basis(n, t, b);
  const int nu = 2000, nphi = 2000;
  long double sum = 0;
  for (int i = 0; i < nu; ++i) {
    const double u = (i + 0.5) / nu, r = std::sqrt(1 - u * u);
    for (int p = 0; p < nphi; ++p) {
      const double phi = 2 * std::numbers::pi * (p + 0.5) / nphi;
      const glm::dvec3 d = u * n + r * (std::cos(phi) * t + std::sin(phi) * b);
      sum += eval_phong_lobe(rho, s, glm::dot(R, d)) * u;
    }
  }
  return double(sum) * (1.0 / nu) * (2 * std::numbers::pi / nphi);
}

TEST(GlossySphere, ConvexObjectShadowedEqualsUnshadowed) {
  const Mesh sphere = make_sphere(1.0, 24, 12);
  const Visibility vis(sphere);
  std::vector<uint32_t> all(sphere.vertex_count());
  for (size_t v = 0; v < all.size(); ++v) all[v] = uint32_t(v);
  const SampleSet s = make_sample_set(2, 256, 5);
  const GlossyMatrices un = compute_glossy_matrices(sphere, all, s, nullptr, false);
  const GlossyMatrices sh = compute_glossy_matrices(sphere, all, s, &vis, true);
  ASSERT_EQ(un.data.size(), all.size() * 81);
  EXPECT_EQ(un.data, sh.data);  // bit for bit: nothing on a convex object blocks n·ω > 0
}

TEST(GlossySphere, SingleCoefficientLightMatchesFunkHecke) {
  // Light L = L_00 only: constant radiance c = L_00·Y_00, so L' = c max(0, n·ω) and by
  // Funk–Hecke and the addition theorem B_N(R) = c Σ_{l≤N} G_l z_l P_l(n·R) (z_l: the clamped
  // cosine's zonal coefficients, sh_irradiance.h). The matrix path (Monte Carlo M on a sphere
  // mesh) must match it within 5 standard errors over seeds; the series itself must approach
  // the exact integral c ∫ G(R·ω)(n·ω) dω — ρ_s c exactly at R = n.
  const Mesh sphere = make_sphere(1.0, 24, 12);
  const Visibility vis(sphere);
  const int order = 6, K = sh_count(order);
  const double rho = 0.6, s = 6.0;
  const GlossyLobe lobe = make_phong_lobe(rho, s, order);
  const glm::dvec3 L00(1.0, 0.5, 0.25);
  std::vector<double> light(size_t(K) * 3, 0.0);
  light[0] = L00.x, light[1] = L00.y, light[2] = L00.z;
  const glm::dvec3 c = L00 / std::sqrt(4 * std::numbers::pi);
  const std::vector<uint32_t> verts = {3, 40, 150};
  for (uint32_t v : verts) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(sphere.normals[v]));
    for (const glm::dvec3 eye : {glm::dvec3(0, 0, 5), glm::dvec3(3, 4, 1)}) {
      const glm::dvec3 view = glm::normalize(eye - glm::dvec3(sphere.positions[v]));
      if (glm::dot(n, view) <= 0.05) continue;  // back-facing: not shaded
      const glm::dvec3 R = reflect_view(n, view);
      double series = 0;
      for (int l = 0; l <= order; ++l)
        series += lobe.zonal[l] * clamped_cosine_zonal(l) * legendre_p(l, glm::dot(n, R));
      std::vector<glm::dvec3> b;
      for (int seed = 0; seed < kSeeds; ++seed) {
        const SampleSet ss = make_sample_set(order, 1024, 101 + seed);
        const GlossyMatrices m = compute_glossy_matrices(sphere, {v}, ss, &vis, true);
        b.push_back(glossy_radiance(lobe, test::matrix_product(), m.data.data(), K, order,
                                    light.data(), n, view));
      }
      glm::dvec3 mean(0.0), var(0.0);
      for (const auto& x : b) mean += x / double(kSeeds);
      for (const auto& x : b) var += (x - mean) * (x - mean) / double(kSeeds - 1);
      for (int ch = 0; ch < 3; ++ch) {
        const double sem = std::sqrt(var[ch] / kSeeds);
        EXPECT_NEAR(mean[ch], c[ch] * series, kSigmas * sem + 1e-7 * std::fabs(c[ch] * series))
            << "vertex " << v << " channel " << ch;
      }
    }
  }
  // The series against the exact integral, at a high order: the truncation error at l = 60 of
  // a C^5 lobe (s = 6) times the kinked cosine, plus the 2-D rule's 1e-6, stays below 1e-5
  // relative (measured ≤ 8e-8 at 0°, 30°, 70°).
  const GlossyLobe hi = make_phong_lobe(rho, s, 60);
  const glm::dvec3 n(0, 0, 1);
  for (const double angle_deg : {0.0, 30.0, 70.0}) {
    const double a = angle_deg * std::numbers::pi / 180;
    const glm::dvec3 R(std::sin(a), 0, std::cos(a));
    double series = 0;
    for (int l = 0; l <= 60; ++l)
      series += hi.zonal[l] * clamped_cosine_zonal(l) * legendre_p(l, std::cos(a));
    const double exact = angle_deg == 0 ? rho : hemisphere_lobe_integral(rho, s, n, R);
    std::printf(
        "glossy sphere, constant light: R at %2.0f deg from n: series(l<=60) %.8f, exact %.8f\n",
        angle_deg, series, exact);
    EXPECT_NEAR(series, exact, 1e-5 * exact) << angle_deg;
  }
  EXPECT_NEAR(hemisphere_lobe_integral(rho, s, n, n), rho, 1e-6 * rho);
}

/// Light with known coefficients (order 2, positive) — see glossy_transfer_test.cpp.
std::vector<double> band_limited_light(int coeffs) {
  const double a[9] = {2.0, 0.30, -0.25, 0.20, 0.10, -0.12, 0.15, 0.08, -0.10};
  std::vector<double> L(size_t(coeffs) * 3, 0.0);
  for (int k = 0; k < 9; ++k)
    L[3 * k] = a[k], L[3 * k + 1] = 0.8 * a[k] * (k % 2 ? -1 : 1), L[3 * k + 2] = 0.5 * a[k];
  return L;
}

RadianceFn band_limited_fn() {
  const std::vector<double> L = band_limited_light(9);
  return [L](const glm::dvec3& d) {
    double y[9];
    eval_sh(2, d, y);
    glm::dvec3 r(0.0);
    for (int k = 0; k < 9; ++k) r += y[k] * glm::dvec3(L[3 * k], L[3 * k + 1], L[3 * k + 2]);
    return r;
  };
}

TEST(GlossyBruteForce, MatrixPathMatchesTexelIntegral) {
  // Shadowed floor vertex next to a sphere, and an unshadowed sphere vertex: the matrix path
  // Σ_l Ĝ_l Σ_m (M·l)_lm Y_lm(R) against Σ_texels G_N(R·ω) V max(0, n·ω) L(ω) ΔΩ with the same
  // Embree visibility. The light is band-limited (order 2 ≤ N) and the lobe is its order-N
  // truncation G_N, so both sides are the same integral: the differences are the sampler's
  // (5 standard errors of a 16-seed mean) and the texel quadrature's, estimated as twice the
  // change from a 64² to a 128² cube map (first order in the texel size at the shadow edge).
  const Mesh mesh = make_sphere_on_plane(1.0, 6.0, 24, 24, 12);
  const Visibility vis(mesh);
  const int order = 4, K = sh_count(order);
  const GlossyLobe lobe = make_phong_lobe(0.5, 8.0, order);
  const std::vector<double> light = band_limited_light(K);
  const EnvMap env64 = bake_envmap(band_limited_fn(), EnvLayout::Cubemap, 64, 1, "test:bl");
  const EnvMap env128 = bake_envmap(band_limited_fn(), EnvLayout::Cubemap, 128, 1, "test:bl");
  // A floor vertex 0.5 from the contact point (in the sphere's shadow) and a sphere vertex.
  size_t floor_v = 0, sphere_v = 0;
  double best_f = 1e30, best_s = 1e30;
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const glm::dvec3 p(mesh.positions[v]);
    const double df =
        glm::length(p - glm::dvec3(0.5, 0, 0.25)) + (mesh.normals[v].y < 0.99f ? 1e9 : 0);
    const double ds =
        glm::length(p - glm::dvec3(0.5, 1.8, 0.6)) + (mesh.normals[v].y > 0.99f ? 1e9 : 0);
    if (df < best_f) best_f = df, floor_v = v;
    if (ds < best_s) best_s = ds, sphere_v = v;
  }
  const auto lobe_fn = [&](double t) { return eval_lobe_truncated(lobe, t); };
  const auto true_lobe = [&](double t) { return eval_phong_lobe(0.5, 8.0, t); };
  for (const size_t v : {floor_v, sphere_v}) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(mesh.normals[v]));
    const glm::dvec3 p(mesh.positions[v]);
    const glm::dvec3 view = glm::normalize(glm::dvec3(-2, 3, 4) - p);
    const glm::dvec3 R = reflect_view(n, view);
    const glm::dvec3 origin = vis.vertex_origin(v);
    const glm::dvec3 b64 = brute_force_glossy(env64, lobe_fn, n, R, &vis, origin);
    const glm::dvec3 b128 = brute_force_glossy(env128, lobe_fn, n, R, &vis, origin);
    const glm::dvec3 truth = brute_force_glossy(env128, true_lobe, n, R, &vis, origin);
    std::vector<glm::dvec3> b;
    for (int seed = 0; seed < kSeeds; ++seed) {
      const SampleSet ss = make_sample_set(order, 4096, 101 + seed);
      const GlossyMatrices m = compute_glossy_matrices(mesh, {uint32_t(v)}, ss, &vis, true);
      b.push_back(glossy_radiance(lobe, test::matrix_product(), m.data.data(), K, order,
                                  light.data(), n, view));
    }
    glm::dvec3 mean(0.0), var(0.0);
    for (const auto& x : b) mean += x / double(kSeeds);
    for (const auto& x : b) var += (x - mean) * (x - mean) / double(kSeeds - 1);
    for (int ch = 0; ch < 3; ++ch) {
      const double sem = std::sqrt(var[ch] / kSeeds), quad = 2.0 * std::fabs(b128[ch] - b64[ch]);
      std::printf(
          "vertex %zu ch %d: matrix %.6f  brute %.6f  |diff| %.2e  (5 s.e. %.2e, quad "
          "%.2e)  single seed %.2e  vs true lobe %.6f\n",
          v, ch, mean[ch], b128[ch], std::fabs(mean[ch] - b128[ch]), kSigmas * sem, quad,
          std::fabs(b[0][ch] - b128[ch]), truth[ch]);
      EXPECT_NEAR(mean[ch], b128[ch], kSigmas * sem + quad) << "vertex " << v << " ch " << ch;
    }
  }
}

}  // namespace
}  // namespace prt
