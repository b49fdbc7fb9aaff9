// Tests of glossy/phong_lobe.h: the moment recurrence against quadrature, the normalisation
// against the clamped cosine of sh_irradiance.h, the large-s limit of [RH02], bad input.
#include "glossy/phong_lobe.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.h"
#include "sh/sh_irradiance.h"

namespace prt {
namespace {

// Gauss–Legendre with 2000 nodes per panel integrates the polynomial t^s P_l (integer s,
// degree ≤ 220) exactly up to rounding: ~1e-15 per node summed → 1e-13. For non-integer s the
// endpoint singularity of t^s limits it to O(n^{−2(s+1)}) = 1.3e-10 at s = 0.5 (n = 2000).
constexpr double kQuadratureTolInteger = 1e-13;
constexpr double kQuadratureTolReal = 1e-9;

TEST(PhongLobe, MomentRecurrenceMatchesQuadrature) {
  for (double s : {0.0, 0.5, 1.0, 2.0, 3.7, 20.0, 200.0}) {
    const bool integer = s == std::floor(s);
    const auto g = [s](double t) { return t < 0.0 ? 0.0 : std::pow(t, s); };
    // project_zonal_quadrature returns 2π √((2l+1)/4π) ∫ g P_l: undo the factor.
    const std::vector<double> q = project_zonal_quadrature(g, 20, 2000);
    for (int l = 0; l <= 20; ++l) {
      const double expect =
          q[l] / (2.0 * std::numbers::pi * std::sqrt((2.0 * l + 1.0) / (4.0 * std::numbers::pi)));
      EXPECT_NEAR(phong_moment(l, s), expect, integer ? kQuadratureTolInteger : kQuadratureTolReal)
          << "s = " << s << ", l = " << l;
    }
  }
}

TEST(PhongLobe, EvenExponentHasExactZeros) {
  // t^4 is an even polynomial of degree 4: ∫_0^1 t^4 P_l = ½ ∫_{−1}^{1} t^4 P_l = 0 for even l > 4.
  for (int l = 6; l <= 30; l += 2) EXPECT_EQ(phong_moment(l, 4.0), 0.0) << l;
  EXPECT_NE(phong_moment(7, 4.0), 0.0);
}

TEST(PhongLobe, ZonalCoefficientsMatchQuadratureOfTheLobe) {
  const double rho = 0.6;
  for (double s : {0.0, 1.0, 8.0, 64.0}) {
    const GlossyLobe lobe = make_phong_lobe(rho, s, 12);
    const std::vector<double> q =
        project_zonal_quadrature([&](double t) { return eval_phong_lobe(rho, s, t); }, 12, 2000);
    for (int l = 0; l <= 12; ++l) {
      EXPECT_NEAR(lobe.zonal[l], q[l], 1e-12) << "s = " << s << ", l = " << l;
      EXPECT_NEAR(lobe.factors[l],
                  std::sqrt(4.0 * std::numbers::pi / (2.0 * l + 1.0)) * lobe.zonal[l], 1e-14);
    }
  }
}

TEST(PhongLobe, ExponentOneIsTheClampedCosine) {
  // s = 1: G(t) = ρ (3/2π) max(0, t), so Ĝ_l = (3ρ/2π) A_l with A_l from [RH01a, eq. 9]
  // (sh_irradiance.h, an independent closed form).
  const double rho = 0.5;
  const GlossyLobe lobe = make_phong_lobe(rho, 1.0, 10);
  for (int l = 0; l <= 10; ++l)
    EXPECT_NEAR(lobe.factors[l], 3.0 * rho / (2.0 * std::numbers::pi) * clamped_cosine_factor(l),
                1e-14)
        << l;
}

TEST(PhongLobe, AlbedoAtNormalIncidenceIsRho) {
  // At R = n, ∫ G(n·ω) max(0, n·ω) dω = ρ_s [Lafortune94]. In SH (Parseval, both functions
  // zonal about n): Σ_l G_l z_l with z_l = clamped_cosine_zonal(l). The tail after l = L falls
  // like L^{-2} for s = 0 (G_l ~ l^{-3/2}, z_l ~ l^{-3/2} on alternating bands); at L = 400 it
  // is below 1e-5·ρ — the tolerance.
  for (double s : {0.0, 3.0, 30.0}) {
    const GlossyLobe lobe = make_phong_lobe(0.7, s, 400);
    double sum = 0.0;
    for (int l = 0; l <= 400; ++l) sum += lobe.zonal[l] * clamped_cosine_zonal(l);
    EXPECT_NEAR(sum, 0.7, 1e-5) << "s = " << s;
  }
}

TEST(PhongLobe, LargeExponentApproachesGaussian) {
  // [RH02, eq. 10]: Λ_l ρ̂_l ≈ exp(−l²/2s) for the (s+1)/(2π) lobe; ours carries (s+2)/(s+1).
  // The approximation's relative error is O(l/s + l⁴/s²) (expanding log Π (s−j+2)/(s+j+1));
  // at s = 2000, l ≤ 12 that is < 2e-2 — the tolerance.
  const double s = 2000.0, rho = 0.4;
  const GlossyLobe lobe = make_phong_lobe(rho, s, 12);
  for (int l = 0; l <= 12; ++l) {
    const double expect = (s + 2.0) / (s + 1.0) * std::exp(-double(l * l) / (2.0 * s));
    EXPECT_NEAR(lobe.factors[l] / rho, expect, 2e-2 * expect) << l;
  }
}

TEST(PhongLobe, LambertLobeIsConstantRhoOverPi) {
  const GlossyLobe lobe = make_lambert_lobe(0.8, 6);
  EXPECT_NEAR(lobe.zonal[0], 0.8 / std::numbers::pi * std::sqrt(4.0 * std::numbers::pi), 1e-15);
  for (int l = 1; l <= 6; ++l) EXPECT_EQ(lobe.zonal[l], 0.0);
  for (double t : {-1.0, -0.3, 0.0, 0.5, 1.0})
    EXPECT_NEAR(eval_lobe_truncated(lobe, t), 0.8 / std::numbers::pi, 1e-15);
}

TEST(PhongLobe, TruncatedLobeIsTheSeriesOfTheZonalCoefficients) {
  // eval_lobe_truncated against the definition, P_l from legendre_p (its own recurrence).
  const GlossyLobe lobe = make_phong_lobe(0.5, 5.0, 9);
  for (double t : {-0.9, -0.2, 0.0, 0.4, 1.0}) {
    double expect = 0.0;
    for (int l = 0; l <= 9; ++l)
      expect +=
          lobe.zonal[l] * std::sqrt((2.0 * l + 1.0) / (4.0 * std::numbers::pi)) * legendre_p(l, t);
    EXPECT_NEAR(eval_lobe_truncated(lobe, t), expect, 1e-14) << t;
  }
  EXPECT_NEAR(legendre_p(3, 0.5), 0.5 * (5.0 * 0.125 - 3.0 * 0.5), 1e-15);
}

TEST(PhongLobe, RejectsBadMaterials) {
  EXPECT_THROW(make_phong_lobe(1.0, 8.0, 2), InputError);
  EXPECT_THROW(make_phong_lobe(-0.1, 8.0, 2), InputError);
  EXPECT_THROW(make_phong_lobe(std::nan(""), 8.0, 2), InputError);
  EXPECT_THROW(make_phong_lobe(0.5, -1.0, 2), InputError);
  EXPECT_THROW(make_phong_lobe(0.5, std::nan(""), 2), InputError);
  EXPECT_THROW(make_phong_lobe(0.5, 2.0 * kMaxPhongExponent, 2), InputError);
  EXPECT_THROW(make_lambert_lobe(1.5, 2), InputError);
  try {
    make_phong_lobe(0.5, -3.0, 2);
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "exponent");
    EXPECT_NE(std::string(e.what()).find("-3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace prt
