// Parts 2 and 3 reference: unshadowed transfer against its closed form, shadowed against
// geometry whose answer is known (a convex object; a point under a sphere).
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "mesh/procedural_mesh.h"
#include "test_helpers.h"
#include "transfer/brute_force.h"
#include "transfer/light.h"

namespace prt {
namespace {

// The closed form itself against the handout's table (normal +Y, T_k/ρ to 6 decimals): this
// pins the SH conventions (z-up, CS phase) the tests below rely on.
TEST(UnshadowedClosedForm, MatchesTheHandoutTable) {
  const double table[9] = {0.282095, -0.325735, 0, 0, 0, 0, -0.078848, 0, -0.136569};
  const std::vector<double> t = test::unshadowed_closed_form(2, {0, 1, 0}, 1.0);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(t[k], table[k], 1e-6) << "k=" << k;
}

// Unshadowed transfer = (ρ/π) A_l Y_lm(n). Tolerance from the sampler, as a t-test: each
// stratified set (one per seed) is an unbiased estimate, so over K = 16 seeds the mean lies
// within 5 standard errors (s/√K, s the sample deviation across seeds) of the exact value
// unless the estimator is biased (p ≈ 2e-4 per check for Student's t with 15 dof). Any of the
// handout's mistakes (1/π, 4π/N, the clamp) is a bias of ≥ 20% and fails by hundreds of
// standard errors. Each seed must also be within 0.01·ρ (the handout's "a few thousandths").
TEST(TransferUnshadowed, MatchesClosedFormWithinSamplingError) {
  const int order = 3, K = 16, N = 1024;
  const double albedo = 0.7;
  const std::vector<glm::dvec3> normals = {{0, 1, 0},
                                           {1, 0, 0},
                                           {0, 0, -1},
                                           glm::normalize(glm::dvec3(1, -2, 3)),
                                           glm::normalize(glm::dvec3(-0.2, 0.1, 0.97))};
  std::vector<SampleSet> sets;
  for (int s = 0; s < K; ++s) sets.push_back(make_sample_set(order, N, 1000 + s));
  for (const auto& n : normals) {
    const std::vector<double> exact = test::unshadowed_closed_form(order, n, albedo);
    const int nc = sh_count(order);
    std::vector<double> sum(nc, 0.0), sum2(nc, 0.0);
    for (const SampleSet& set : sets) {
      TransferVertex v;
      v.normal = n;
      v.albedo = albedo;
      std::vector<double> t(nc, 0.0);
      lesson().transfer_unshadowed(v, set, t.data());
      for (int k = 0; k < nc; ++k) {
        EXPECT_NEAR(t[k], exact[k], 0.01 * albedo) << "k=" << k;
        sum[k] += t[k];
        sum2[k] += t[k] * t[k];
      }
    }
    for (int k = 0; k < nc; ++k) {
      const double mean = sum[k] / K;
      const double sd = std::sqrt(std::max(0.0, (sum2[k] - K * mean * mean) / (K - 1)));
      EXPECT_NEAR(mean, exact[k], 5 * sd / std::sqrt(double(K)) + 1e-12)
          << "k=" << k << " n=(" << n.x << "," << n.y << "," << n.z << ")";
    }
  }
}

// On a convex mesh no ray from a vertex (offset along its normal) can hit the mesh (see
// visibility.h: some incident face's plane separates the ray from the mesh), so shadowed and
// unshadowed transfer are the same sums: equal to the last bit. Also 1e5 from the origin, with
// a sphere big enough (r = 100) that float rounding there (≤ 4e-3) keeps it convex (the
// facets' sagitta is 100·(1 − cos(π/32)) ≈ 0.48).
void check_convex(Mesh mesh) {
  const SampleSet samples = make_sample_set(2, 256, 3);
  Visibility vis(mesh);
  TransferSolver solver(mesh, std::vector<double>(mesh.vertex_count(), 0.8), samples, &vis);
  const std::vector<double> u = solver.unshadowed(lesson());
  const std::vector<double> s = solver.shadowed(lesson(), false);
  EXPECT_GT(solver.rays_traced(), 0u);
  EXPECT_EQ(solver.rays_occluded(), 0u);
  ASSERT_EQ(u.size(), s.size());
  for (size_t i = 0; i < u.size(); ++i) ASSERT_EQ(u[i], s[i]) << "vertex " << i / 9;
}
TEST(TransferShadowed, ConvexObjectAloneEqualsUnshadowed) {
  check_convex(make_sphere(1.0, 32, 16));
}
TEST(TransferShadowed, ConvexObjectFarFromOriginEqualsUnshadowed) {
  Mesh m = make_sphere(100.0, 32, 16);
  test::translate(m, {1e5, 1e5, -1e5});
  check_convex(m);
}

// A point on a plane under a sphere of radius r centred at height h above it sees the sphere
// as a cone of half-angle α, sin α = r/h, around its normal. With constant radiance c:
//   B = (ρ/π) c ∫_{outside the cone} cos θ dω = (ρ/π) c (π − π sin²α) = ρ c (1 − r²/h²).
// Tolerances:
//   PRT (Monte Carlo): with jittered strata only the strata cut by the cone's edge vary;
//   there are M ≤ 4 · 2π sin α / √(4π/N) of them, each contributing a variance ≤ (w f_max)²/4
//   (w = 4π/N, f_max = (ρ/π) c · Y_00 · 2√π, the integrand of B): σ ≤ √M · w · f_max / 2.
//   Allow 5σ, plus 1e-3·B for the tessellated sphere (its silhouette is inscribed in the
//   ideal one: radius short by ≤ 1 − cos(π/128) = 3e-4, sin²α by ≤ 6e-4 relative).
//   Brute force over a 128² cube map: ~256 texels on the cone's edge, each wrong by ≤ its
//   1.3e-4 sr · (ρ/π)c, summing like a random walk: < 3e-3·B.
TEST(TransferShadowed, PointOnPlaneUnderSphere) {
  const double r = 0.5, h = 1.0, albedo = 0.6;
  const glm::dvec3 c(1.0, 0.5, 0.25);
  Mesh mesh = make_plane(8.0, 8);  // vertex 40 of the 9×9 grid is the centre
  Mesh sphere = make_sphere(r, 128, 64);
  test::translate(sphere, {0, h, 0});
  mesh.append(sphere);
  size_t centre = SIZE_MAX;
  for (size_t v = 0; v < mesh.vertex_count(); ++v)
    if (glm::length(glm::dvec3(mesh.positions[v])) < 1e-6 && mesh.normals[v].y > 0.99f) centre = v;
  ASSERT_NE(centre, SIZE_MAX);

  const int N = 16384;
  const SampleSet samples = make_sample_set(0, N, 5);
  const std::vector<double> albedo_v(mesh.vertex_count(), albedo);
  Visibility vis(mesh);
  const double T0 = test::shadowed_at(mesh, centre, albedo, samples, vis)[0];
  const EnvMap env = test::constant_cubemap(c, 128);
  const std::vector<double> L = compute_light(lesson(), env, 0);

  const double sin_a = r / h;
  const double M = 4 * 2 * std::numbers::pi * sin_a / std::sqrt(4 * std::numbers::pi / N);
  const double w = 4 * std::numbers::pi / N;
  const std::vector<glm::dvec3> bf = brute_force_radiance(mesh, albedo_v, env, &vis, {centre});
  for (int ch = 0; ch < 3; ++ch) {
    const double exact = albedo * c[ch] * (1 - sin_a * sin_a);
    const double f_max = albedo / std::numbers::pi * c[ch];
    const double sigma = std::sqrt(M) * w * f_max / 2;
    EXPECT_NEAR(T0 * L[ch], exact, 5 * sigma + 1e-3 * exact) << "channel " << ch;
    EXPECT_NEAR(bf[0][ch], exact, 3e-3 * exact) << "channel " << ch;
  }
  // Unshadowed there would be ρc: the shadow is real (25% darker), not noise.
  EXPECT_LT(T0 * L[0], 0.8 * albedo * c[0]);
}

}  // namespace
}  // namespace prt
