// Part 4 reference: one bounce of interreflection, checked in a closed room where each bounce
// is a known factor, and the driver's sum over bounces (the geometric series).
#include <cmath>
#include <filesystem>
#include <numbers>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "core/npy.h"
#include "mesh/procedural_mesh.h"
#include "precompute/precompute.h"
#include "test_helpers.h"

namespace prt {
namespace {

// Inside a closed box every ray hits a wall. If the previous bounce is the same vector K at
// every point, one bounce at x is
//   T^b(x) = (ρ/π) · w Σ_{n·ω_i > 0} (n·ω_i) · K = ρ · c(x) · K,   c(x) = (w/π) Σ_{n·ω_i>0} n·ω_i,
// where c(x) → 1 (∫ cos over the hemisphere is π) and is computed here from the samples only.
// Interpolating a field that lies in K·[a, b] stays in it, so by induction
//   T^b(x) ∈ ρ^b K · [(1 − ε)^b, (1 + ε)^b],   ε = max_x |c(x) − 1|.
// A bounce weighted 1/N is 4π× off, one that adds T^{b−1} is off by K, a recursion by far more.
constexpr double kRho = 0.5;

double epsilon_of(const Mesh& mesh, const SampleSet& s) {
  double eps = 0;
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(mesh.normals[v]));
    double sum = 0;
    for (const auto& d : s.dirs) sum += std::max(0.0, glm::dot(n, d));
    eps = std::max(eps, std::abs(s.weight * sum / std::numbers::pi - 1));
  }
  return eps;
}

const std::vector<double> kK = {1.0, 0.5, -0.25, 0.125, 0.0, -1.0, 2.0, 0.3, -0.7};

TEST(TransferBounce, ClosedBoxEachBounceScalesByAlbedo) {
  const Mesh mesh = make_closed_box(2.0, 8);
  const SampleSet samples = make_sample_set(2, 1024, 9);
  Visibility vis(mesh);
  TransferSolver solver(mesh, std::vector<double>(mesh.vertex_count(), kRho), samples, &vis);
  // No light gets in: every traced ray is blocked and the shadowed transfer is exactly 0.
  const std::vector<double> shadowed = solver.shadowed(lesson(), true);
  EXPECT_EQ(solver.rays_occluded(), solver.rays_traced());
  for (double t : shadowed) ASSERT_EQ(t, 0.0);

  const double eps = epsilon_of(mesh, samples);
  EXPECT_LT(eps, 0.01);  // the sampler's hemisphere integral; the bound below uses it
  std::vector<double> prev;
  for (size_t v = 0; v < mesh.vertex_count(); ++v) prev.insert(prev.end(), kK.begin(), kK.end());
  for (int b = 1; b <= 3; ++b) {
    prev = solver.bounce(lesson(), prev, "bounce");
    const double scale = std::pow(kRho, b), slack = std::pow(1 + eps, b) - 1;
    for (size_t v = 0; v < mesh.vertex_count(); ++v)
      for (int k = 0; k < 9; ++k)
        ASSERT_NEAR(prev[v * 9 + k], scale * kK[k], scale * std::abs(kK[k]) * slack + 1e-15)
            << "bounce " << b << " vertex " << v << " k " << k;
  }
}

// Through the driver: bounce 0 = K everywhere (via --inputs-from, the grading path), B bounces:
//   interreflected = K (1 + ρ + ρ² + … + ρ^B)    — the geometric series, → K/(1 − ρ),
// each term within the bound above.
TEST(TransferBounce, DriverSumsTheGeometricSeries) {
  namespace fs = std::filesystem;
  const fs::path ref = fs::temp_directory_path() / ("prtlab_ir_test_" + std::to_string(::getpid()));
  fs::create_directories(ref);
  PrecomputeInputs in;
  in.lesson = lesson();
  in.mesh = make_closed_box(2.0, 6);
  in.albedo.assign(in.mesh.vertex_count(), kRho);
  in.env = test::constant_cubemap({1, 1, 1}, 4);
  in.prt.order = 2;
  in.prt.samples = 1024;
  in.prt.bounces = 4;
  in.prt.seed = 2;
  in.prt.modes = {TransferMode::Interreflected};
  const size_t nv = in.mesh.vertex_count();
  std::vector<float> k0;
  for (size_t v = 0; v < nv; ++v) k0.insert(k0.end(), kK.begin(), kK.end());  // exact in f32
  write_npy((ref / "transfer_shadowed.npy").string(), k0.data(), {nv, 9});
  std::vector<double> light(27, 0.0);
  write_npy((ref / "light.npy").string(), light.data(), {9, 3});

  PrecomputeOptions opt;
  opt.use_cache = false;
  opt.inputs_from = ref.string();
  const PrecomputeResult r = run_precompute(in, opt);
  fs::remove_all(ref);
  ASSERT_EQ(r.transfers.size(), 1u);
  const double eps = epsilon_of(in.mesh, make_sample_set(2, 1024, 2));
  double series = 0, slack = 0;
  for (int b = 0; b <= in.prt.bounces; ++b) {
    series += std::pow(kRho, b);
    slack += std::pow(kRho, b) * (std::pow(1 + eps, b) - 1);
  }
  for (size_t v = 0; v < nv; ++v)
    for (int k = 0; k < 9; ++k)
      ASSERT_NEAR(r.transfers[0].second[v * 9 + k], series * kK[k],
                  std::abs(kK[k]) * slack + 1e-6 * std::abs(kK[k]) * series)  // + float32
          << "vertex " << v << " k " << k;
}

// An open box with a ball: bounced light only adds (T_0 ≥ 0 everywhere, so every bounce's
// T_0 is ≥ 0), and each bounce is at most ρ(1 + ε) times the largest value of the one before.
TEST(TransferBounce, OpenBoxBouncesAreNonNegativeAndShrink) {
  const Mesh mesh = make_open_box_with_object(2.0, 8, 0.5, 24, 12);
  const SampleSet samples = make_sample_set(2, 1024, 4);
  Visibility vis(mesh);
  const double rho = 0.8;
  TransferSolver solver(mesh, std::vector<double>(mesh.vertex_count(), rho), samples, &vis);
  std::vector<double> prev = solver.shadowed(lesson(), true);
  const double eps = epsilon_of(mesh, samples);
  double prev_max = 0;
  for (size_t v = 0; v < mesh.vertex_count(); ++v) prev_max = std::max(prev_max, prev[v * 9]);
  for (int b = 1; b <= 3; ++b) {
    prev = solver.bounce(lesson(), prev, "bounce");
    double mx = 0, total = 0;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      ASSERT_GE(prev[v * 9], 0.0) << "bounce " << b << " vertex " << v;
      mx = std::max(mx, prev[v * 9]);
      total += prev[v * 9];
    }
    EXPECT_GT(total, 0.0) << "bounce " << b;
    EXPECT_LE(mx, rho * (1 + eps) * prev_max) << "bounce " << b;
    prev_max = mx;
  }
}

}  // namespace
}  // namespace prt
