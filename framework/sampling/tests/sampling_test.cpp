// Tests of the generator and the stratified sets: published PCG32 output, exact stratum
// occupancy, Monte Carlo integrals within bounds derived from the strata, the horizon.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "sampling/gauss_legendre.h"
#include "sampling/pcg32.h"
#include "sampling/sample_set.h"
#include "sampling/sphere_sampling.h"
#include "sh/sh.h"

namespace prt {
namespace {

TEST(Pcg32, PublishedDemoOutput) {
  // pcg32-demo of the PCG paper's minimal C library, seed 42, stream 54: its first six
  // outputs (also reproduced by a 10-line Python big-integer transcription of pcg_basic.c).
  Pcg32 rng(42, 54);
  const uint32_t expected[6] = {0xa15c02b7, 0x7b47f409, 0xba1d3330,
                                0x83d2f293, 0xbfa4784b, 0xcbed606e};
  for (uint32_t e : expected) EXPECT_EQ(rng.next_u32(), e);
}

TEST(Pcg32, DoubleAndFloatConversions) {
  // (0xa15c02b7 << 32 | 0x7b47f409) >> 11, times 2^-53 — worked out from the outputs above.
  Pcg32 a(42, 54);
  EXPECT_EQ(a.next_double(), double((0xa15c02b7ULL << 32 | 0x7b47f409ULL) >> 11) * 0x1p-53);
  Pcg32 b(42, 54);
  EXPECT_EQ(b.next_float(), float(0xa15c02b7u >> 8) * 0x1p-24f);
  Pcg32 c(1, 2);
  for (int i = 0; i < 100000; ++i) {
    const double d = c.next_double();
    ASSERT_TRUE(d >= 0.0 && d < 1.0);
    const float f = c.next_float();
    ASSERT_TRUE(f >= 0.0f && f < 1.0f);
  }
}

TEST(Pcg32, StreamsDifferAndBoundedIsInRange) {
  Pcg32 s1(42, 1), s2(42, 2), s1b(42, 1);
  int same = 0;
  for (int i = 0; i < 64; ++i) {
    const uint32_t v = s1.next_u32();
    same += v == s2.next_u32();
    EXPECT_EQ(v, s1b.next_u32());
  }
  EXPECT_LE(same, 1);
  Pcg32 r(7, 7);
  std::vector<int> hist(7, 0);
  for (int i = 0; i < 70000; ++i) ++hist[r.next_bounded(7)];
  // Binomial(70000, 1/7): σ ≈ 92.6; 6σ ≈ 556.
  for (int h : hist) EXPECT_NEAR(h, 10000, 556);
}

TEST(Strata, GridShapes) {
  auto g = strata_grid(100);
  EXPECT_EQ(g.rows, 10);
  EXPECT_EQ(g.cols, 10);
  g = strata_grid(1000);  // largest divisor ≤ 31.6 is 25
  EXPECT_EQ(g.rows, 25);
  EXPECT_EQ(g.cols, 40);
  g = strata_grid(101);  // prime: strips
  EXPECT_EQ(g.rows, 1);
  EXPECT_EQ(g.cols, 101);
  g = strata_grid(1);
  EXPECT_EQ(g.rows * g.cols, 1);
  EXPECT_THROW(strata_grid(0), InputError);
}

/// Index of the (cosθ, φ) stratum of a sphere direction, inverting z = 1 − 2u1, φ = 2πu2.
int sphere_stratum(const glm::dvec3& d, const StrataGrid& g) {
  const double u1 = (1.0 - d.z) / 2.0;
  double phi = std::atan2(d.y, d.x);
  if (phi < 0) phi += 2 * std::numbers::pi;
  const int i = std::min(g.rows - 1, int(u1 * g.rows));
  const int j = std::min(g.cols - 1, int(phi / (2 * std::numbers::pi) * g.cols));
  return i * g.cols + j;
}

TEST(SphereSampling, OneSamplePerStratumAndUnitLength) {
  for (size_t n : {size_t(100), size_t(1000), size_t(4096), size_t(101)}) {
    const std::vector<glm::dvec3> d = sample_sphere_stratified(n, 5);
    ASSERT_EQ(d.size(), n);
    const StrataGrid g = strata_grid(n);
    std::vector<int> count(n, 0);
    for (size_t i = 0; i < n; ++i) {
      ASSERT_NEAR(glm::length(d[i]), 1.0, 1e-15);
      const int s = sphere_stratum(d[i], g);
      ++count[s];
      EXPECT_EQ(s, int(i)) << "samples come in row-major stratum order";
    }
    for (int c : count) EXPECT_EQ(c, 1);
  }
}

TEST(SphereSampling, Deterministic) {
  const auto a = sample_sphere_stratified(64, 99), b = sample_sphere_stratified(64, 99);
  const auto c = sample_sphere_stratified(64, 100);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // The first sample by hand: stratum (0, 0) of 8×8, ξ from Pcg32(99, kSphereStream).
  Pcg32 rng(99, kSphereStream);
  const double xi1 = rng.next_double(), xi2 = rng.next_double();
  const double z = 1 - 2 * (xi1 / 8), phi = 2 * std::numbers::pi * (xi2 / 8),
               s = std::sqrt(1 - z * z);
  EXPECT_NEAR(a[0].x, s * std::cos(phi), 1e-15);
  EXPECT_NEAR(a[0].y, s * std::sin(phi), 1e-15);
  EXPECT_EQ(a[0].z, z);
}

/// Upper bound on the standard deviation of the stratified estimate (4π/n) Σ f(ω_i) for a
/// function with |∇f| ≤ grad on the sphere: each stratum's sample varies within
/// osc ≤ grad · geodesic diameter, so its variance is ≤ osc²/4; the diameter is bounded by
/// (π/2) · chord, chord² ≤ Δz² + Δs² + s_max²·Δφ² (s = sinθ over the stratum's z-range).
double stratified_sigma_bound(const StrataGrid& g, double grad) {
  double var = 0;
  const double dphi = 2 * std::numbers::pi / g.cols;
  for (int i = 0; i < g.rows; ++i) {
    const double z0 = 1 - 2.0 * (i + 1) / g.rows, z1 = 1 - 2.0 * i / g.rows;
    auto sn = [](double z) { return std::sqrt(std::max(0.0, 1 - z * z)); };
    const double smax = (z0 <= 0 && z1 >= 0) ? 1.0 : std::max(sn(z0), sn(z1));
    const double smin = std::min(sn(z0), sn(z1));
    const double chord2 =
        (z1 - z0) * (z1 - z0) + (smax - smin) * (smax - smin) + smax * smax * dphi * dphi;
    const double osc = grad * (std::numbers::pi / 2) * std::sqrt(chord2);
    var += g.cols * osc * osc / 4;
  }
  const double n = double(g.rows) * g.cols;
  return 4 * std::numbers::pi / n * std::sqrt(var);
}

TEST(SphereSampling, LowOrderShIntegralsWithinStratificationBound) {
  constexpr size_t kN = 10000;
  constexpr int kOrder = 3;
  const SampleSet set = make_sample_set(kOrder, kN, 2024);
  const StrataGrid g = strata_grid(kN);
  for (int l = 0; l <= kOrder; ++l) {
    // |∇Y_lm| ≤ √(l(l+1)(2l+1)/(4π)) (the addition theorem summed over m).
    const double grad = std::sqrt(l * (l + 1.0) * (2 * l + 1.0) / (4 * std::numbers::pi));
    const double tol = 6 * stratified_sigma_bound(g, grad);
    for (int m = -l; m <= l; ++m) {
      double sum = 0;
      for (size_t i = 0; i < set.count(); ++i) sum += set.sh_of(i)[sh_index(l, m)];
      const double integral = set.weight * sum,
                   expect = l == 0 ? std::sqrt(4 * std::numbers::pi) : 0.0;
      if (l == 0) {
        EXPECT_NEAR(integral, expect, 1e-12);  // every sample gives Y_00 exactly
      } else {
        EXPECT_NEAR(integral, expect, tol) << "l=" << l << " m=" << m;
      }
      if (m == l && l > 0)
        std::printf("l=%d m=%d: |error| %.3g, 6-sigma bound %.3g\n", l, m,
                    std::abs(integral - expect), tol);
    }
  }
  // The mean direction: (x, y, z) are √(4π/3)·(−Y_11, −Y_1-1, Y_10), so the bound of l = 1.
  glm::dvec3 mean(0.0);
  for (const glm::dvec3& d : set.dirs) mean += d;
  mean /= double(kN);
  const double tol1 = 6 * stratified_sigma_bound(g, 1.0) / (4 * std::numbers::pi);  // |∇x| ≤ 1
  EXPECT_LE(glm::length(mean), std::sqrt(3.0) * tol1);
}

TEST(SampleSet, TableWeightAndValidation) {
  const SampleSet set = make_sample_set(4, 400, 1);
  EXPECT_EQ(set.order, 4);
  EXPECT_EQ(set.coeffs, 25);
  ASSERT_EQ(set.count(), 400u);
  ASSERT_EQ(set.sh.size(), 400u * 25u);
  EXPECT_DOUBLE_EQ(set.weight * 400, 4 * std::numbers::pi);
  EXPECT_EQ(set.dirs, sample_sphere_stratified(400, 1));
  std::vector<double> y(25);
  for (size_t i = 0; i < set.count(); i += 37) {
    eval_sh(4, set.dirs[i], y.data());
    for (int k = 0; k < 25; ++k) EXPECT_EQ(set.sh_of(i)[k], y[k]);
  }
  EXPECT_THROW(make_sample_set(-1, 100, 1), InputError);
  EXPECT_THROW(make_sample_set(2, 0, 1), InputError);
}

std::vector<glm::dvec3> test_normals() {
  std::vector<glm::dvec3> n = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  n.push_back(glm::normalize(glm::dvec3(1e-9, -1e-9, -1)));  // [Duff17]'s delicate region
  n.push_back(glm::normalize(glm::dvec3(0.3, -0.7, 0.2)));
  n.push_back(glm::normalize(glm::dvec3(-0.9, 0.1, -0.4)));
  return n;
}

TEST(HemisphereSampling, NeverBelowHorizonAndOneSamplePerStratum) {
  constexpr size_t kN = 4096;
  const StrataGrid g = strata_grid(kN);
  for (HemisphereDensity dens : {HemisphereDensity::Uniform, HemisphereDensity::Cosine}) {
    for (const glm::dvec3& n : test_normals()) {
      const auto d = sample_hemisphere_stratified(kN, n, 3, dens);
      ASSERT_EQ(d.size(), kN);
      glm::dvec3 t, b;
      orthonormal_basis(n, t, b);
      EXPECT_NEAR(glm::dot(glm::cross(t, b), n), 1.0, 1e-15);
      std::vector<int> count(kN, 0);
      for (const glm::dvec3& w : d) {
        ASSERT_GT(glm::dot(n, w), 0.0);
        ASSERT_NEAR(glm::length(w), 1.0, 1e-15);
        // Back to the square: u1 = 1 − cosθ (uniform) or 1 − cos²θ (cosine), u2 = φ/2π.
        const double c = glm::dot(n, w);
        const double u1 = dens == HemisphereDensity::Uniform ? 1 - c : 1 - c * c;
        double phi = std::atan2(glm::dot(b, w), glm::dot(t, w));
        if (phi < 0) phi += 2 * std::numbers::pi;
        const int i = std::min(g.rows - 1, int(u1 * g.rows));
        const int j = std::min(g.cols - 1, int(phi / (2 * std::numbers::pi) * g.cols));
        ++count[i * g.cols + j];
      }
      for (int c : count) ASSERT_EQ(c, 1);
    }
  }
  EXPECT_THROW(sample_hemisphere_stratified(16, {0, 0, 2}, 1, HemisphereDensity::Uniform),
               InputError);
}

TEST(HemisphereSampling, MeanCosineMatchesDensity) {
  // E[cosθ] = 1/2 under the uniform density, 2/3 under the cosine density. cosθ depends on u1
  // only, so each stratum row's spread in cosθ (osc) bounds its variance by osc²/4.
  constexpr size_t kN = 10000;
  const StrataGrid g = strata_grid(kN);
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.2, 0.5, -0.8));
  for (HemisphereDensity dens : {HemisphereDensity::Uniform, HemisphereDensity::Cosine}) {
    const bool cosine = dens == HemisphereDensity::Cosine;
    const auto d = sample_hemisphere_stratified(kN, n, 11, dens);
    double mean = 0, var = 0;
    for (const glm::dvec3& w : d) mean += glm::dot(n, w) / kN;
    for (int i = 0; i < g.rows; ++i) {
      const double a = double(i) / g.rows, b = double(i + 1) / g.rows;
      const double osc = cosine ? std::sqrt(1 - a) - std::sqrt(1 - b) : b - a;
      var += g.cols * osc * osc / 4;
    }
    const double tol = 6 * std::sqrt(var) / kN;
    EXPECT_NEAR(mean, cosine ? 2.0 / 3.0 : 0.5, tol);
    // ∫ max(0, n·ω) dω = π through the importance-sampling estimator mean(cos / pdf).
    double est = 0;
    for (const glm::dvec3& w : d) {
      const double c = glm::dot(n, w);
      est += c / (cosine ? cosine_hemisphere_pdf(c) : uniform_hemisphere_pdf()) / kN;
    }
    EXPECT_NEAR(est, std::numbers::pi, cosine ? 1e-12 : 2 * std::numbers::pi * tol)
        << "cosine: zero variance";
  }
}

TEST(HemisphereSampling, PdfsAndWarpsAgree) {
  EXPECT_DOUBLE_EQ(uniform_sphere_pdf() * 4 * std::numbers::pi, 1.0);
  EXPECT_DOUBLE_EQ(uniform_hemisphere_pdf() * 2 * std::numbers::pi, 1.0);
  EXPECT_DOUBLE_EQ(cosine_hemisphere_pdf(0.5), 0.5 / std::numbers::pi);
  EXPECT_EQ(cosine_hemisphere_pdf(-0.5), 0.0);
  // Corners of the square stay on/above the horizon.
  EXPECT_GE(square_to_uniform_hemisphere({1.0, 0.3}).z, kMinHemisphereCos);
  EXPECT_GE(square_to_cosine_hemisphere({1.0, 0.3}).z, kMinHemisphereCos);
  EXPECT_EQ(square_to_uniform_sphere({0.0, 0.0}), glm::dvec3(0, 0, 1));
}

// Gauss–Legendre against closed forms [AS64, Table 25.4]: n = 2 → ±1/√3, weights 1;
// n = 3 → 0, ±√(3/5), weights 8/9, 5/9. Tolerance 4e-16: Newton stops at |dz| < 1e-16, so a node
// is within a couple of ulps of the root (|x| ≤ 1, ulp 2.2e-16), and so is its weight.
TEST(GaussLegendre, ClosedFormNodesAndWeights) {
  constexpr double kTol = 4e-16;
  std::vector<double> x, w;
  gauss_legendre(2, x, w);
  ASSERT_EQ(x.size(), 2u);
  EXPECT_NEAR(x[0], -1 / std::sqrt(3.0), kTol);
  EXPECT_NEAR(x[1], 1 / std::sqrt(3.0), kTol);
  EXPECT_NEAR(w[0], 1.0, 2 * kTol);
  EXPECT_NEAR(w[1], 1.0, 2 * kTol);
  gauss_legendre(3, x, w);
  ASSERT_EQ(x.size(), 3u);
  EXPECT_NEAR(x[0], -std::sqrt(0.6), kTol);
  EXPECT_EQ(x[1], 0.0);
  EXPECT_NEAR(x[2], std::sqrt(0.6), kTol);
  EXPECT_NEAR(w[0], 5.0 / 9.0, 2 * kTol);
  EXPECT_NEAR(w[1], 8.0 / 9.0, 2 * kTol);
  EXPECT_NEAR(w[2], 5.0 / 9.0, 2 * kTol);
}

// Exact for x^k, k ≤ 2n − 1: ∫_{−1}^{1} x^k dx = 2/(k+1) for even k, 0 for odd k; and not exact
// for k = 2n while that error is large enough to see (the rule's limit, so the check can fail).
// Tolerance 1e-14: Σ|w_i x_i^k| ≤ 2, each term rounded to ~n·ulp by the node error and the power, n
// ≤ 24.
TEST(GaussLegendre, ExactUpToDegree2nMinus1) {
  constexpr double kTol = 1e-14;
  for (int n = 1; n <= 24; ++n) {
    std::vector<double> x, w;
    gauss_legendre(n, x, w);
    ASSERT_EQ(x.size(), static_cast<size_t>(n));
    for (int i = 1; i < n; ++i) EXPECT_LT(x[i - 1], x[i]) << "n=" << n;
    for (int k = 0; k <= 2 * n; ++k) {
      double q = 0;
      for (int i = 0; i < n; ++i) q += w[i] * std::pow(x[i], k);
      const double exact = k % 2 ? 0.0 : 2.0 / (k + 1);
      if (k < 2 * n) {
        EXPECT_NEAR(q, exact, kTol) << "n=" << n << " k=" << k;
      } else if (n <=
                 8) {  // error 2^{2n+1}(n!)^4/((2n+1)((2n)!)^2) [AS64, 25.4.29]: 4.6e-5 at n = 8
        EXPECT_GT(std::fabs(q - exact), 1e-6) << "n=" << n << " k=" << k;
      }
    }
  }
}

}  // namespace
}  // namespace prt
