// Tests of the SH basis against independent values: the mpmath reference in tests/data (made by
// tools/make_sh_reference.py from the explicit Legendre polynomial, exact rationals), the
// anchors' hard-coded values, quadrature orthonormality, and the slow long-double path.
#include "sh/sh.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/npy.h"
#include "sh/tests/quadrature.h"

namespace prt {
namespace {

constexpr int kRefLmax = 100;
const std::string kData = "framework/sh/tests/data/";  // tests run from the repository root

struct Reference {
  int lmax = 0;
  std::vector<glm::dvec3> dirs;
  std::vector<double> values;  // dirs.size() × sh_count(lmax)
  const double* row(size_t i) const { return values.data() + i * sh_count(lmax); }
};

Reference load_reference(const std::string& dirs_file, const std::string& values_file, int lmax) {
  Reference r;
  r.lmax = lmax;
  const std::vector<double> d = read_npy_checked(dirs_file, {-1, 3}).to_f64();
  for (size_t i = 0; i + 2 < d.size(); i += 3) r.dirs.emplace_back(d[i], d[i + 1], d[i + 2]);
  r.values = read_npy_checked(values_file, {long(r.dirs.size()), sh_count(lmax)}).to_f64();
  return r;
}

/// Reference values at the stored double directions, l ≤ 100.
const Reference& reference() {
  static const Reference ref =
      load_reference(kData + "sh_reference_dirs.npy", kData + "sh_reference_values.npy", 100);
  return ref;
}

/// Reference values at the same directions rounded to float, l ≤ 30.
const Reference& reference_f32() {
  static const Reference ref = load_reference(kData + "sh_reference_dirs_f32.npy",
                                              kData + "sh_reference_values_f32.npy", 30);
  return ref;
}

/// Largest |fast − reference| over all reference directions and all l ≤ lmax.
double max_error_double(int lmax) {
  const Reference& ref = reference();
  double worst = 0;
  std::vector<double> y(static_cast<size_t>(sh_count(kRefLmax)));
  for (size_t i = 0; i < ref.dirs.size(); ++i) {
    eval_sh(kRefLmax, ref.dirs[i], y.data());
    for (int k = 0; k < sh_count(lmax); ++k)
      worst = std::max(worst, std::abs(y[k] - ref.row(i)[k]));
  }
  return worst;
}

TEST(ShEval, MatchesHighPrecisionReferenceDouble) {
  ASSERT_GE(reference().dirs.size(), 10u);
  // Targets from the brief; the recurrence has O(l) rounding steps of ~1e-16 on values ≤ 4.
  const double e30 = max_error_double(30), e100 = max_error_double(100);
  std::printf("eval_sh double: max |error| l<=30: %.3g, l<=100: %.3g\n", e30, e100);
  EXPECT_LE(e30, 1e-13);
  EXPECT_LE(e100, 1e-12);
}

TEST(ShEval, MatchesHighPrecisionReferenceFloat) {
  const Reference& ref = reference_f32();
  constexpr int kL = 30;
  double worst = 0;
  std::vector<float> y(static_cast<size_t>(sh_count(kL)));
  for (size_t i = 0; i < ref.dirs.size(); ++i) {
    eval_sh(kL, glm::vec3(ref.dirs[i]), y.data());  // dirs are exact floats
    for (int k = 0; k < sh_count(kL); ++k) worst = std::max(worst, std::abs(y[k] - ref.row(i)[k]));
  }
  std::printf("eval_sh float: max |error| l<=30: %.3g\n", worst);
  // The reference is taken at the float-rounded inputs themselves, so this is arithmetic
  // error alone: ≤ l·min(l, 1/θ) recurrence steps of 6e-8 relative on values ≤ 3 (the l² regime
  // is reached near the poles) — 2e-5 is the brief's target.
  EXPECT_LE(worst, 2e-5);
}

TEST(ShEval, AnchorValuesAt123) {
  // Hard-coded check values for d = (1,2,3)/√14 (z-up, CS phase), quoted to 15 digits.
  const glm::dvec3 d = glm::dvec3(1, 2, 3) / std::sqrt(14.0);
  const double expected[9] = {0.282094791773878,  -0.261169028265409, 0.391753542398113,
                              -0.130584514132704, 0.156078347227440,  -0.468235041682320,
                              0.292863596305911,  -0.234117520841160, -0.117058760420580};
  double y[9];
  eval_sh(2, d, y);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(y[k], expected[k], 1e-14) << "k=" << k;
  // Band 1 sign pattern: Y_1^{-1} = −c·y, Y_1^0 = c·z, Y_1^1 = −c·x, c = √(3/4π).
  const double c = std::sqrt(3.0 / (4.0 * std::numbers::pi));
  EXPECT_NEAR(y[1], -c * d.y, 1e-16);
  EXPECT_NEAR(y[2], c * d.z, 1e-16);
  EXPECT_NEAR(y[3], -c * d.x, 1e-16);
}

TEST(ShEval, PolesAreExact) {
  constexpr int kL = 100;
  std::vector<double> n(sh_count(kL)), s(sh_count(kL));
  eval_sh(kL, glm::dvec3(0, 0, 1), n.data());
  eval_sh(kL, glm::dvec3(0, 0, -1), s.data());
  for (int l = 0; l <= kL; ++l) {
    const double v = std::sqrt((2.0 * l + 1.0) / (4.0 * std::numbers::pi));
    // P_l(±1) = (±1)^l; ~l rounding steps of 1.1e-16 relative.
    const double tol = 4e-16 * (l + 1) * v;
    EXPECT_NEAR(n[sh_index(l, 0)], v, tol) << "l=" << l;
    EXPECT_NEAR(s[sh_index(l, 0)], (l % 2 ? -v : v), tol) << "l=" << l;
    for (int m = -l; m <= l; ++m) {
      if (m == 0) continue;
      EXPECT_EQ(n[sh_index(l, m)], 0.0) << "l=" << l << " m=" << m;
      EXPECT_EQ(s[sh_index(l, m)], 0.0) << "l=" << l << " m=" << m;
    }
  }
}

TEST(ShEval, SlowPathAgreesWithFastAndReference) {
  const Reference& ref = reference();
  double worst_fast = 0, worst_ref = 0;
  std::vector<double> y(sh_count(kRefLmax));
  for (size_t i = 0; i < ref.dirs.size(); ++i) {
    eval_sh(kRefLmax, ref.dirs[i], y.data());
    for (int l = 0; l <= kRefLmax; ++l) {
      for (int m = -l; m <= l; ++m) {
        const double slow = eval_sh_slow(l, m, ref.dirs[i]);
        worst_fast = std::max(worst_fast, std::abs(slow - y[sh_index(l, m)]));
        worst_ref = std::max(worst_ref, std::abs(slow - ref.row(i)[sh_index(l, m)]));
      }
    }
  }
  std::printf("eval_sh_slow: max |slow-fast| %.3g, |slow-ref| %.3g (l<=100)\n", worst_fast,
              worst_ref);
  EXPECT_LE(worst_ref, 1e-12);
  EXPECT_LE(worst_fast, 2e-12);
}

TEST(ShEval, BeyondCachedTable) {
  // l = 150 goes through the per-call table; compare with the slow path at a generic direction.
  constexpr int kL = 150;
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, -0.5, 0.81));
  std::vector<double> y(sh_count(kL));
  eval_sh(kL, d, y.data());
  for (int m : {-150, -77, -3, 0, 1, 64, 149, 150}) {
    EXPECT_NEAR(y[sh_index(kL, m)], eval_sh_slow(kL, m, d), 1e-11) << "m=" << m;
  }
  for (double v : y) ASSERT_TRUE(std::isfinite(v));
}

TEST(ShEval, OrthonormalUnderExactQuadrature) {
  // Gauss–Legendre in cosθ × equally spaced φ integrates Y_i Y_j exactly for l ≤ kL.
  constexpr int kL = 10, kN = kL + 1, kPhi = 2 * kL + 2;
  std::vector<double> gx, gw;
  test::gauss_legendre(kN, gx, gw);
  const int K = sh_count(kL);
  std::vector<double> gram(K * K, 0.0), y(K);
  for (int i = 0; i < kN; ++i) {
    const double s = std::sqrt((1 - gx[i]) * (1 + gx[i]));
    for (int j = 0; j < kPhi; ++j) {
      const double phi = 2 * std::numbers::pi * (j + 0.5) / kPhi;
      eval_sh(kL, glm::dvec3(s * std::cos(phi), s * std::sin(phi), gx[i]), y.data());
      const double w = gw[i] * 2 * std::numbers::pi / kPhi;
      for (int a = 0; a < K; ++a)
        for (int b = 0; b < K; ++b) gram[a * K + b] += w * y[a] * y[b];
    }
  }
  double worst = 0;
  for (int a = 0; a < K; ++a)
    for (int b = 0; b < K; ++b) worst = std::max(worst, std::abs(gram[a * K + b] - (a == b)));
  EXPECT_LE(worst, 1e-13);  // sums of ~250 products of O(1) values, rounding only
}

TEST(ShEval, SumMatchesDotProduct) {
  const glm::dvec3 d = glm::normalize(glm::dvec3(-0.2, 0.9, 0.1));
  std::vector<double> c(sh_count(4));
  for (size_t k = 0; k < c.size(); ++k) c[k] = std::sin(1.0 + k);
  double expect = 0;
  for (int l = 0; l <= 4; ++l)
    for (int m = -l; m <= l; ++m) expect += c[sh_index(l, m)] * eval_sh_slow(l, m, d);
  EXPECT_NEAR(eval_sh_sum(4, c.data(), d), expect, 1e-14);
}

}  // namespace
}  // namespace prt
