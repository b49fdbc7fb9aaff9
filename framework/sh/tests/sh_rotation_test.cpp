// Tests of ShRotation against definitions that do not use the recurrence: evaluating the
// rotated band-limited function (Σ L'_k Y_k(ω) = Σ L_k Y_k(R⁻¹ω), exact for any order), the
// explicit band-1 table, orthogonality, composition, and the Euler helper on axis images.
#include "sh/sh_rotation.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "sh/sh.h"
#include "sh/tests/test_random.h"

namespace prt {
namespace {

using test::random_rotation;
using test::random_unit;
using test::Rng;

double max_orthogonality_error(const ShRotation& rot, int l) {
  const double* d = rot.band(l);
  const int n = 2 * l + 1;
  double worst = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double dot = 0;
      for (int k = 0; k < n; ++k) dot += d[i * n + k] * d[j * n + k];
      worst = std::max(worst, std::abs(dot - (i == j ? 1.0 : 0.0)));
    }
  return worst;
}

TEST(ShRotation, RotatedFunctionMatchesEvaluationAtInverseDirection) {
  // The definition L'(ω) = L(R⁻¹ω) checked pointwise; both sides use only eval_sh.
  Rng rng(7);
  for (int order : {2, 8, 30}) {
    const glm::dmat3 R = random_rotation(rng);
    const ShRotation rot(R, order);
    std::vector<double> L(sh_count(order));
    for (double& c : L) c = 2 * rng.next_double() - 1;
    const std::vector<double> Lr = rot.apply(L);
    double worst = 0, scale = 0;
    for (int i = 0; i < 50; ++i) {
      const glm::dvec3 w = random_unit(rng);
      const double rotated = eval_sh_sum(order, Lr.data(), w);
      const double direct = eval_sh_sum(order, L.data(), glm::transpose(R) * w);
      worst = std::max(worst, std::abs(rotated - direct));
      scale = std::max(scale, std::abs(direct));
    }
    std::printf("order %d: max |L'(w) - L(R^-1 w)| = %.3g (|L| up to %.3g)\n", order, worst, scale);
    // Rounding: Σ of (order+1)² products of O(1) values, each rotated coefficient carrying the
    // D error (≤ 1e-13 at order 30): 1e-11 leaves room; a wrong sign or index gives O(1).
    EXPECT_LE(worst, 1e-11) << "order " << order;
  }
}

TEST(ShRotation, BandOneIsThePermutedMatrix) {
  Rng rng(11);
  const glm::dmat3 R = random_rotation(rng);
  const ShRotation rot(R, 1);
  auto r = [&](int row, int col) { return R[col][row]; };  // glm is column-major
  // SH order (y, z, x) with CS signs (−, +, −): written out by hand.
  const double expected[3][3] = {
      {r(1, 1), -r(1, 2), r(1, 0)}, {-r(2, 1), r(2, 2), -r(2, 0)}, {r(0, 1), -r(0, 2), r(0, 0)}};
  for (int m = -1; m <= 1; ++m)
    for (int n = -1; n <= 1; ++n) EXPECT_DOUBLE_EQ(rot.element(1, m, n), expected[m + 1][n + 1]);
  EXPECT_EQ(rot.element(0, 0, 0), 1.0);
}

TEST(ShRotation, IdentityGivesIdentity) {
  const ShRotation rot(glm::dmat3(1.0), 20);
  for (int l = 0; l <= 20; ++l)
    for (int m = -l; m <= l; ++m)
      for (int n = -l; n <= l; ++n)
        EXPECT_NEAR(rot.element(l, m, n), m == n ? 1.0 : 0.0, 1e-14) << l << " " << m << " " << n;
}

TEST(ShRotation, BandsAreOrthogonal) {
  Rng rng(3);
  const ShRotation rot(random_rotation(rng), 60);
  const double e30 = max_orthogonality_error(rot, 30), e60 = max_orthogonality_error(rot, 60);
  std::printf("max |D D^T - I|: l=10 %.3g, l=30 %.3g, l=60 %.3g\n",
              max_orthogonality_error(rot, 10), e30, e60);
  EXPECT_LE(e30, 1e-12);
  EXPECT_LE(e60, 1e-9);  // no target at 60: a guard against blow-up (error grows with l)
}

TEST(ShRotation, CompositionIsMatrixProduct) {
  Rng rng(5);
  const glm::dmat3 A = random_rotation(rng), B = random_rotation(rng);
  constexpr int kOrder = 10;
  const ShRotation ra(A, kOrder), rb(B, kOrder), rab(A * B, kOrder);
  double worst = 0;
  for (int l = 0; l <= kOrder; ++l) {
    const int n = 2 * l + 1;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double prod = 0;
        for (int k = 0; k < n; ++k) prod += ra.band(l)[i * n + k] * rb.band(l)[k * n + j];
        worst = std::max(worst, std::abs(prod - rab.band(l)[i * n + j]));
      }
  }
  EXPECT_LE(worst, 1e-13);  // rounding only at l ≤ 10
}

TEST(ShRotation, LightAtPlusZMovesToRTimesPlusZ) {
  // The convention in words: a lobe of light around +Z, after rotating the environment by R,
  // comes from R·(+Z). Rx(90°) takes +Z to −Y.
  const glm::dmat3 R = rotation_from_euler_xyz_deg({90, 0, 0});
  std::vector<double> L(sh_count(3), 0.0);
  L[sh_index(1, 0)] = 1.0;
  L[sh_index(2, 0)] = 0.5;
  L[sh_index(3, 0)] = 0.25;
  const std::vector<double> Lr = ShRotation(R, 3).apply(L);
  EXPECT_NEAR(eval_sh_sum(3, Lr.data(), {0, -1, 0}), eval_sh_sum(3, L.data(), {0, 0, 1}), 1e-14);
  EXPECT_NEAR(eval_sh_sum(3, Lr.data(), {0, 0, 1}), eval_sh_sum(3, L.data(), {0, 1, 0}), 1e-14);
}

TEST(ShRotation, RgbAndInPlace) {
  Rng rng(9);
  const ShRotation rot(random_rotation(rng), 4);
  const int K = sh_count(4);
  std::vector<double> rgb(K * 3), ch[3];
  for (int c = 0; c < 3; ++c) ch[c].resize(K);
  for (int k = 0; k < K; ++k)
    for (int c = 0; c < 3; ++c) ch[c][k] = rgb[k * 3 + c] = rng.next_double() - 0.5;
  const std::vector<double> out = rot.apply(rgb, 3);
  for (int c = 0; c < 3; ++c) {
    const std::vector<double> one = rot.apply(ch[c]);
    for (int k = 0; k < K; ++k) EXPECT_EQ(out[k * 3 + c], one[k]);
  }
  std::vector<double> inplace = rgb;
  rot.apply_rgb(inplace.data(), inplace.data());
  EXPECT_EQ(inplace, out);
  EXPECT_THROW(rot.apply(ch[0], 3), InputError);
}

TEST(ShRotation, RejectsNonRotations) {
  EXPECT_THROW(ShRotation(glm::dmat3(2.0), 2), InputError);
  glm::dmat3 mirror(1.0);
  mirror[0][0] = -1;  // det = −1
  EXPECT_THROW(ShRotation(mirror, 2), InputError);
  glm::dmat3 nan(1.0);
  nan[1][2] = std::nan("");
  EXPECT_THROW(ShRotation(nan, 2), InputError);
  EXPECT_THROW(ShRotation(glm::dmat3(1.0), -1), InputError);
}

TEST(ShRotation, EulerXyzIsRzRyRx) {
  auto near = [](glm::dvec3 a, glm::dvec3 b) { return glm::length(a - b) < 1e-15; };
  // Each axis alone, right-handed: Rx(90) y→z, Ry(90) z→x, Rz(90) x→y.
  EXPECT_TRUE(near(rotation_from_euler_xyz_deg({90, 0, 0}) * glm::dvec3(0, 1, 0), {0, 0, 1}));
  EXPECT_TRUE(near(rotation_from_euler_xyz_deg({0, 90, 0}) * glm::dvec3(0, 0, 1), {1, 0, 0}));
  EXPECT_TRUE(near(rotation_from_euler_xyz_deg({0, 0, 90}) * glm::dvec3(1, 0, 0), {0, 1, 0}));
  // X first, then Y, then Z: y →(Rx 90) z →(Ry 90) x →(Rz 90) y.
  EXPECT_TRUE(near(rotation_from_euler_xyz_deg({90, 90, 0}) * glm::dvec3(0, 1, 0), {1, 0, 0}));
  EXPECT_TRUE(near(rotation_from_euler_xyz_deg({90, 90, 90}) * glm::dvec3(0, 1, 0), {0, 1, 0}));
  const glm::dmat3 R = rotation_from_euler_xyz_deg({10, -35, 123});
  EXPECT_NEAR(glm::determinant(R), 1.0, 1e-15);
}

}  // namespace
}  // namespace prt
