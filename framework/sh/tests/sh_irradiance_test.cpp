// Tests of the clamped-cosine convolution against quadrature, the published constants, the
// analytic irradiance of a directional light, and the two forms against each other.
#include "sh/sh_irradiance.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "sh/sh.h"
#include "sh/sh_rotation.h"
#include "sh/tests/quadrature.h"
#include "sh/tests/test_random.h"

namespace prt {
namespace {

TEST(ShIrradiance, FactorsMatchQuadratureOfClampedCosine) {
  // A_l = 2π ∫_0^1 t P_l(t) dt; a 40-point Gauss rule mapped to [0, 1] is exact for the
  // degree-(l+1) integrand up to l = 78.
  std::vector<double> x, w;
  test::gauss_legendre(40, x, w);
  for (int l = 0; l <= 60; ++l) {
    double integral = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      const double t = 0.5 * (x[i] + 1);
      integral += 0.5 * w[i] * t * test::legendre(l, t);
    }
    // P_l by Bonnet is accurate to ~l·1e-16; the integral is O(1/l²).
    EXPECT_NEAR(clamped_cosine_factor(l), 2 * std::numbers::pi * integral, 1e-13) << "l=" << l;
  }
}

TEST(ShIrradiance, PublishedFactors) {
  EXPECT_DOUBLE_EQ(clamped_cosine_factor(0), std::numbers::pi);
  EXPECT_DOUBLE_EQ(clamped_cosine_factor(1), 2 * std::numbers::pi / 3);
  EXPECT_DOUBLE_EQ(clamped_cosine_factor(2), std::numbers::pi / 4);
  EXPECT_EQ(clamped_cosine_factor(3), 0.0);
  EXPECT_DOUBLE_EQ(clamped_cosine_factor(4), -std::numbers::pi / 24);
  EXPECT_EQ(clamped_cosine_factor(5), 0.0);
  EXPECT_DOUBLE_EQ(clamped_cosine_factor(6), std::numbers::pi / 64);
  EXPECT_EQ(clamped_cosine_factor(201), 0.0);
  EXPECT_TRUE(std::isfinite(clamped_cosine_factor(1000)));
  EXPECT_NE(clamped_cosine_factor(1000), 0.0);
}

TEST(ShIrradiance, EnergyCapturedPerOrder) {
  // ∫ max(0, cosθ)² dω = 2π/3; the fraction through l = 0, 1, 2 is 3/8, 7/8, 127/128.
  const double total = 2 * std::numbers::pi / 3;
  double sum = 0;
  const double expected[3] = {3.0 / 8, 7.0 / 8, 127.0 / 128};
  for (int l = 0; l <= 2; ++l) {
    sum += clamped_cosine_zonal(l) * clamped_cosine_zonal(l);
    EXPECT_NEAR(sum / total, expected[l], 1e-15) << "l=" << l;
  }
  for (int l = 3; l <= 400; ++l) sum += clamped_cosine_zonal(l) * clamped_cosine_zonal(l);
  EXPECT_NEAR(sum / total, 1.0, 1e-6);  // the tail falls as l^-4: ≈ 4e-8 left beyond 400
}

TEST(ShIrradiance, DirectionalLightOrderTwo) {
  // A unit directional light along s has L_lm = Y_lm(s). Its order-2 irradiance is
  // E(t) = Σ_l A_l (2l+1)/(4π) P_l(t) = 3/32 + t/2 + 15t²/32, t = n·s.
  const glm::dvec3 s = glm::normalize(glm::dvec3(0.3, -0.4, 0.8));
  std::vector<double> L = eval_sh(2, s), E(9);
  irradiance_coeffs(L.data(), 2, E.data());
  test::Rng rng(17);
  for (int i = 0; i < 20; ++i) {
    const glm::dvec3 n = test::random_unit(rng);
    const double t = glm::dot(n, s);
    EXPECT_NEAR(eval_irradiance(E.data(), 2, n), 3.0 / 32 + t / 2 + 15 * t * t / 32, 1e-15);
  }
}

TEST(ShIrradiance, MatrixConstants) {
  const IrradianceMatrixConstants c = irradiance_matrix_constants();
  // The decimal values printed in [RH01a, eq. 13]. The paper computed them from basis
  // constants already rounded to 6 digits (0.488603, 0.315392, ...), so c2 and c3 are off in
  // the 6th digit (0.5116634 and 0.7431239 exactly): 1.5e-6 allows that and still catches a
  // wrong formula. The exact forms are checked through MatrixFormAgreesWithSeries.
  EXPECT_NEAR(c.c1, 0.429043, 1.5e-6);
  EXPECT_NEAR(c.c2, 0.511664, 1.5e-6);
  EXPECT_NEAR(c.c3, 0.743125, 1.5e-6);
  EXPECT_NEAR(c.c4, 0.886227, 1.5e-6);
  EXPECT_NEAR(c.c5, 0.247708, 1.5e-6);
}

TEST(ShIrradiance, MatrixFormAgreesWithSeries) {
  test::Rng rng(23);
  for (int trial = 0; trial < 5; ++trial) {
    // RGB interleaved, to exercise the stride; each channel checked separately.
    std::vector<double> L(27), E(27);
    for (double& v : L) v = 2 * rng.next_double() - 1;
    irradiance_coeffs(L.data(), 2, E.data(), 3);
    for (int c = 0; c < 3; ++c) {
      const glm::dmat4 M = irradiance_matrix(L.data() + c, 3);
      std::vector<double> Ec(9);
      for (int k = 0; k < 9; ++k) Ec[k] = E[k * 3 + c];
      for (int i = 0; i < 10; ++i) {
        const glm::dvec3 n = test::random_unit(rng);
        EXPECT_NEAR(eval_irradiance_matrix(M, n), eval_irradiance(Ec.data(), 2, n), 1e-14);
      }
    }
  }
}

TEST(ShIrradiance, ZonalRotateIsTheAdditionTheorem) {
  // Σ_m f_lm Y_lm(ω) must equal z_l Y_l0 evaluated at the angle between dir and ω:
  // z_l √((2l+1)/(4π)) P_l(dir·ω).
  constexpr int kOrder = 12;
  std::vector<double> z(kOrder + 1), f(sh_count(kOrder));
  for (int l = 0; l <= kOrder; ++l) z[l] = std::cos(0.3 * l) / (1 + l);
  test::Rng rng(29);
  const glm::dvec3 dir = test::random_unit(rng);
  zonal_rotate(z.data(), kOrder, dir, f.data());
  for (int i = 0; i < 20; ++i) {
    const glm::dvec3 w = test::random_unit(rng);
    double expect = 0;
    for (int l = 0; l <= kOrder; ++l)
      expect += z[l] * std::sqrt((2 * l + 1) / (4 * std::numbers::pi)) *
                test::legendre(l, glm::dot(dir, w));
    EXPECT_NEAR(eval_sh_sum(kOrder, f.data(), w), expect, 1e-14);
  }
  // The same as rotating the zonal vector with a rotation that takes +Z to dir.
  const glm::dvec3 zaxis(0, 0, 1), axis = glm::cross(zaxis, dir);
  const double sa = glm::length(axis), ca = dir.z;
  const glm::dvec3 a = axis / sa;
  const glm::dmat3 K(0, a.z, -a.y, -a.z, 0, a.x, a.y, -a.x, 0);
  const glm::dmat3 R = glm::dmat3(1.0) + sa * K + (1 - ca) * K * K;
  std::vector<double> zv(sh_count(kOrder), 0.0);
  for (int l = 0; l <= kOrder; ++l) zv[sh_index(l, 0)] = z[l];
  const std::vector<double> rotated = ShRotation(R, kOrder).apply(zv);
  for (int k = 0; k < sh_count(kOrder); ++k) EXPECT_NEAR(rotated[k], f[k], 1e-14) << "k=" << k;
}

TEST(ShIrradiance, InPlaceAndHigherOrder) {
  std::vector<double> L(sh_count(6), 1.0);
  irradiance_coeffs(L.data(), 6, L.data());
  EXPECT_DOUBLE_EQ(L[0], std::numbers::pi);
  EXPECT_DOUBLE_EQ(L[sh_index(4, -3)], -std::numbers::pi / 24);
  EXPECT_EQ(L[sh_index(5, 5)], 0.0);
}

}  // namespace
}  // namespace prt
