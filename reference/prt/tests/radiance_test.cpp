// The whole reference pipeline (project_light + transfer + the shader's dot products) against
// brute-force quadrature over every envmap texel with ray-traced visibility (brute_force.h).
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "envmap/procedural_envmap.h"
#include "mesh/procedural_mesh.h"
#include "test_helpers.h"
#include "transfer/brute_force.h"
#include "transfer/light.h"

namespace prt {
namespace {

// The light L(ω) = (1 + 0.6 y + 0.3 xz)·(1, 0.8, 0.6) is a band-2 polynomial (y is band 1,
// xz band 2), so at order 2 it is exactly its own projection and
//   Σ_k T_k L_k = (ρ/π) w Σ_i V_i (n·ω_i)⁺ L(ω_i)
// is a Monte Carlo estimate of the brute-force B = (ρ/π) ∫ V (n·ω)⁺ L dω (projection error
// ~1e-5 at 64²). Tolerance per vertex: as in diffuse_transfer_test, only jittered strata cut by
// a visibility edge vary; every edge here (the ball's silhouette, the floor's horizon) is at
// most a great circle, so M ≤ 4·2π/√(4π/N) strata, σ ≤ √M · w · f_max/2 with
// f_max = (ρ/π)·max L, and we allow 5σ + the brute force's own error at 64² (edge texels:
// ~256 of 5e-4 sr, random walk: < 0.2 f_max·1e-2). The RMS over vertices must be ≤ σ.
TEST(Radiance, PrtMatchesBruteForceWithVisibility) {
  const Mesh mesh = make_sphere_on_plane(1.0, 4.0, 8, 24, 12);
  const std::vector<double> albedo(mesh.vertex_count(), 0.8);
  const glm::dvec3 tint(1.0, 0.8, 0.6);
  auto radiance = [&](const glm::dvec3& d) { return (1 + 0.6 * d.y + 0.3 * d.x * d.z) * tint; };
  const EnvMap env = bake_envmap(radiance, EnvLayout::Cubemap, 64, 1, "test:band2");
  const int N = 16384;
  const SampleSet samples = make_sample_set(2, N, 11);
  Visibility vis(mesh);
  TransferSolver solver(mesh, albedo, samples, &vis);
  const std::vector<double> L = compute_light(lesson(), env, 2);

  std::vector<size_t> some;
  for (size_t v = 0; v < mesh.vertex_count(); v += 5) some.push_back(v);
  const double w = 4 * std::numbers::pi / N,
               M = 4 * 2 * std::numbers::pi / std::sqrt(4 * std::numbers::pi / N);
  const double f_max = 0.8 / std::numbers::pi * 1.9;
  const double sigma = std::sqrt(M) * w * f_max / 2, quad = 2e-3 * f_max;

  for (int shadowed = 0; shadowed < 2; ++shadowed) {
    const std::vector<double> T =
        shadowed ? solver.shadowed(lesson(), false) : solver.unshadowed(lesson());
    const std::vector<glm::dvec3> B = prt_radiance(T, 9, L);
    const std::vector<glm::dvec3> ref =
        brute_force_radiance(mesh, albedo, env, shadowed ? &vis : nullptr, some);
    double sq = 0;
    for (size_t j = 0; j < some.size(); ++j)
      for (int c = 0; c < 3; ++c) {
        const double d = B[some[j]][c] - ref[j][c];
        sq += d * d;
        EXPECT_NEAR(B[some[j]][c], ref[j][c], 5 * sigma + quad)
            << (shadowed ? "shadowed" : "unshadowed") << " vertex " << some[j] << " channel " << c;
      }
    EXPECT_LE(std::sqrt(sq / (3 * some.size())), sigma) << (shadowed ? "shadowed" : "unshadowed");
  }
}

}  // namespace
}  // namespace prt
