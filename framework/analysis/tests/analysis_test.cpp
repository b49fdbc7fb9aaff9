// Tests of prtlab_analysis against independent derivations: Gauss–Legendre integrals for the
// closed-form vMF coefficients, the analytic irradiance of a constant and of a band-limited
// light, exact power laws, and the ringing formula of a unit directional light.
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "analysis/analytic_envmap.h"
#include "analysis/error_metrics.h"
#include "analysis/irradiance_compare.h"
#include "analysis/ringing.h"
#include "analysis/sh_projection.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"

namespace prt {
namespace {

/// P_l(t) by the three-term recurrence (Bonnet), independent of sh.cpp.
double legendre(int l, double t) {
  double p0 = 1, p1 = t;
  if (l == 0) return p0;
  for (int k = 2; k <= l; ++k) {
    const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
    p0 = p1, p1 = p2;
  }
  return p1;
}

/// ∫_{-1}^{1} f(t) dt by composite Gauss–Legendre (4 points on each of m panels).
template <typename F>
double integrate(F f, int m = 2000) {
  const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                       0.8611363115940526};
  const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                       0.3478548451374538};
  double s = 0;
  for (int p = 0; p < m; ++p) {
    const double a = -1 + 2.0 * p / m, b = -1 + 2.0 * (p + 1) / m, h = (b - a) / 2, c = (a + b) / 2;
    for (int i = 0; i < 4; ++i) s += w[i] * h * f(c + h * x[i]);
  }
  return s;
}

TEST(AnalyticEnvmap, ScaledBesselMatchesLegendreIntegral) {
  // e^{-κ} i_l(κ) = ½ ∫ e^{κ(t−1)} P_l(t) dt; the panel rule is exact to ~1e-15 here.
  for (double kappa : {0.5, 3.0, 8.0, 30.0})
    for (int l : {0, 1, 2, 5, 10}) {
      const double ref =
          0.5 * integrate([&](double t) { return std::exp(kappa * (t - 1)) * legendre(l, t); });
      EXPECT_NEAR(scaled_spherical_bessel_i(l, kappa), ref, 1e-12 * std::max(1.0, std::abs(ref)))
          << "l=" << l << " kappa=" << kappa;
    }
}

TEST(AnalyticEnvmap, ClosedFormsMatchStratifiedMonteCarlo) {
  // An estimate that shares nothing with the closed forms: stratified Monte Carlo with 2^18
  // samples (one jittered point per equal-area cell, error ∝ N^{-3/4} ≈ 9e-5 for these smooth
  // lights, measured ≤ 3e-4 of |L00|): tolerance 2e-3 of |L00|. (The texel quadrature of the
  // same lights, N⁻², is tested with the reference's Part 1 in reference/prt/tests/.)
  const BandLimitedLight bl;
  const VmfLight vmf;
  for (int which = 0; which < 2; ++which) {
    const RadianceFn fn = which == 0 ? bl.radiance() : vmf.radiance();
    const auto exact = which == 0 ? bl.coeffs(4) : vmf.coeffs(4);
    const auto got = project_function_mc(fn, 4, size_t{1} << 18, 5, MonteCarloKind::Stratified);
    for (int k = 0; k < sh_count(4); ++k)
      EXPECT_NEAR(got[k * 3], exact[k], 2e-3 * exact[0]) << which << " k=" << k;
  }
}

TEST(SweepTools, PowerLawFitRecoversSlope) {
  std::vector<double> x, y;
  for (double v = 4; v < 1000; v *= 2) x.push_back(v), y.push_back(3.0 * std::pow(v, -2.0));
  const PowerLawFit f = fit_power_law(x, y);
  EXPECT_NEAR(f.slope, -2.0, 1e-12);
  EXPECT_NEAR(std::exp(f.intercept), 3.0, 1e-10);
}

TEST(SweepTools, MonteCarloPlainConvergesAsNMinusHalf) {
  // RMS over 32 seeds: the fitted slope of a N^{-1/2} law has a spread of ~0.05 here.
  const VmfLight vmf;
  std::vector<double> x, y;
  for (size_t n : {64u, 256u, 1024u, 4096u}) {
    double sq = 0;
    for (int s = 1; s <= 32; ++s) {
      const auto c = project_function_mc(vmf.radiance(), 2, n, s, MonteCarloKind::Plain);
      std::vector<double> c0(9);
      for (int k = 0; k < 9; ++k) c0[k] = c[k * 3];
      const double e = relative_rms_error(c0, vmf.coeffs(2));
      sq += e * e;
    }
    x.push_back(double(n)), y.push_back(std::sqrt(sq / 32));
  }
  EXPECT_NEAR(fit_power_law(x, y).slope, -0.5, 0.1);
}

TEST(Irradiance, ConstantMapGivesPi) {
  // ∫ 1·max(0, n·ω) dω = π for every n; texel sums with exact weights: error O(N⁻²) ≈ 1e-3 at N=32.
  const EnvMap env = sample_envmap_at_centres([](const glm::dvec3&) { return glm::dvec3(1.0); },
                                              EnvLayout::Cubemap, 32, "one");
  for (const auto& E : exact_irradiance(env, fibonacci_sphere(20)))
    EXPECT_NEAR(E.x, std::numbers::pi, 2e-3);
}

TEST(Irradiance, BandLimitedLightMatchesAnalyticIrradiance) {
  // For L of degree ≤ 2 the exact irradiance is Σ A_l L_lm Y_lm [RH01a] with A_0 = π,
  // A_1 = 2π/3, A_2 = π/4 typed here (not taken from sh_irradiance). Brute force at 64²: ~1e-3.
  const BandLimitedLight bl;
  const auto L = bl.coeffs(2);
  const double A[3] = {std::numbers::pi, 2 * std::numbers::pi / 3, std::numbers::pi / 4};
  const EnvMap env = sample_envmap_at_centres(bl.radiance(), EnvLayout::Cubemap, 64, "bl");
  const auto normals = fibonacci_sphere(30);
  const auto E = exact_irradiance(env, normals);
  for (size_t j = 0; j < normals.size(); ++j) {
    const auto y = eval_sh(2, normals[j]);
    double ref = 0;
    for (int l = 0; l <= 2; ++l)
      for (int m = -l; m <= l; ++m) ref += A[l] * L[sh_index(l, m)] * y[sh_index(l, m)];
    EXPECT_NEAR(E[j].x, ref, 2e-3 * ref);
  }
  // And the SH estimate of order 2 (the light's exact coefficients, in every channel) has (almost)
  // no truncation error here: relative RMS < 1e-3.
  std::vector<double> light(27);
  for (int k = 0; k < 9; ++k) light[k * 3] = light[k * 3 + 1] = light[k * 3 + 2] = L[k];
  const auto errs = irradiance_errors(light, 2, E, normals, 2);
  EXPECT_LT(errs[2].rel_rms, 1e-3);
  EXPECT_GT(errs[0].rel_rms, 0.05);  // order 0 misses the bands 1, 2 of this light
}

TEST(Ringing, UnitSunOrder2Formula) {
  // E₂(t) = 3/32 + t/2 + 15t²/32 for a unit directional light (derived from A_l Y_l0² sums).
  const glm::dvec3 d(0, 0, 1);
  const auto E = to_irradiance(sun_sky_coeffs(2, 0.0, 1.0, d), 2);
  for (double t : {-1.0, -8.0 / 15.0, 0.0, 0.5, 1.0}) {
    const glm::dvec3 n(std::sqrt(1 - t * t), 0, t);
    EXPECT_NEAR(eval_sh_sum(2, E.data(), n), 3.0 / 32 + t / 2 + 15 * t * t / 32, 1e-13);
  }
  const auto dirs = fibonacci_sphere(4000);
  EXPECT_NEAR(min_over_directions(E, 2, dirs), -19.0 / 480, 1e-4);  // grid spacing ~0.03 rad
}

TEST(Ringing, DeringingRemovesNegativeIrradiance) {
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, 0.9, 0.2));
  auto dirs = fibonacci_sphere(2000);
  dirs.push_back(-d);
  const auto E =
      to_irradiance(sun_sky_coeffs(2, 1.0, 1e3 * std::numbers::pi, d), 2);  // ratio 1000 ≫ 25.3
  ASSERT_LT(min_over_directions(E, 2, dirs), 0);
  const double h = dering_hann_width(E, 2, dirs);
  EXPECT_GE(min_over_directions(windowed(E, 2, ShWindow::Hann, h), 2, dirs), 0);
  EXPECT_LT(h, 1e3);
  EXPECT_GT(h, 1.0);
  // Below the threshold ratio (25.3) nothing needs removing.
  const auto E10 = to_irradiance(sun_sky_coeffs(2, 1.0, 10 * std::numbers::pi, d), 2);
  EXPECT_GT(min_over_directions(E10, 2, dirs), 0);
}

}  // namespace
}  // namespace prt
