// Stiff and extreme cases of the SH math and the envmaps: high orders at and next to the poles,
// huge dynamic range (float vs double accumulation), ringing and its windows, tiny and large
// envmaps. Expected values: the addition theorem Σ_m Y_lm² = (2l+1)/4π, Gauss–Legendre
// quadrature for orthonormality, closed forms of ringing, exact solid-angle sums.
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "analysis/error_metrics.h"
#include "analysis/ringing.h"
#include "envmap/procedural_envmap.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"
#include "sh/sh_rotation.h"

namespace prt {
namespace {

/// Directions at and next to the poles (±Z is the SH axis), and a generic one.
std::vector<glm::dvec3> pole_directions() {
  std::vector<glm::dvec3> d;
  for (double s : {1.0, -1.0}) {
    d.push_back({0, 0, s});
    for (double eps : {1e-15, 1e-12, 1e-8, 1e-4})
      d.push_back(glm::normalize(glm::dvec3(eps, 0.5 * eps, s)));
  }
  d.push_back(glm::normalize(glm::dvec3(1, 2, 3)));
  return d;
}

TEST(HighOrder, AdditionTheoremToL100AtPoles) {
  // Σ_m Y_lm(d)² = (2l+1)/(4π) for every unit d (addition theorem, P_l(1) = 1). Tolerance:
  // eval_sh's own error (≤ 2e-13 absolute to l = 100, sh.h) times √(2l+1) terms → 1e-10 relative.
  constexpr int L = 100;
  std::vector<double> y(static_cast<size_t>(sh_count(L)));
  for (const auto& d : pole_directions()) {
    eval_sh(L, d, y.data());
    for (int l = 0; l <= L; ++l) {
      double s = 0;
      for (int m = -l; m <= l; ++m) {
        const double v = y[static_cast<size_t>(sh_index(l, m))];
        ASSERT_TRUE(std::isfinite(v)) << "l=" << l << " m=" << m;
        s += v * v;
      }
      EXPECT_NEAR(s, (2 * l + 1) / (4 * std::numbers::pi), 1e-10 * (2 * l + 1))
          << "l=" << l << " d.z=" << d.z;
    }
  }
}

TEST(HighOrder, OrthonormalAtL100ByGaussLegendre) {
  // Product rule: n Gauss–Legendre nodes in z and 2n+2 uniform φ: exact for degree ≤ 2n−1 in z
  // and |m| ≤ n in φ. n = 101 integrates products of two degree-100 harmonics exactly.
  constexpr int L = 100, n = 101, nphi = 2 * n + 2;
  std::vector<double> z(n), w(n);
  for (int i = 0; i < n; ++i) {  // Newton on P_n from the Chebyshev guess
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    z[i] = x, w[i] = 2 / ((1 - x * x) * dp * dp);
  }
  // Columns checked: all of band 100 and band 99 against themselves and each other, plus Y00.
  std::vector<int> cols{0};
  for (int m = -L; m <= L; ++m) cols.push_back(sh_index(L, m));
  for (int m = -(L - 1); m <= L - 1; m += 7) cols.push_back(sh_index(L - 1, m));
  const size_t nc = cols.size();
  std::vector<double> gram(nc * nc, 0.0), y(static_cast<size_t>(sh_count(L))), sel(nc);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < nphi; ++j) {
      const double phi = 2 * std::numbers::pi * j / nphi, r = std::sqrt((1 - z[i]) * (1 + z[i]));
      eval_sh(L, glm::dvec3(r * std::cos(phi), r * std::sin(phi), z[i]), y.data());
      const double wt = w[i] * 2 * std::numbers::pi / nphi;
      for (size_t a = 0; a < nc; ++a) sel[a] = y[static_cast<size_t>(cols[a])];
      for (size_t a = 0; a < nc; ++a)
        for (size_t b = a; b < nc; ++b) gram[a * nc + b] += wt * sel[a] * sel[b];
    }
  double worst = 0;
  for (size_t a = 0; a < nc; ++a)
    for (size_t b = a; b < nc; ++b)
      worst = std::max(worst, std::abs(gram[a * nc + b] - (a == b ? 1.0 : 0.0)));
  std::printf("[stability] max |<Y_a, Y_b> - delta_ab| over bands 0, 99, 100: %.2e\n", worst);
  EXPECT_LT(worst, 1e-10);  // quadrature exact; rounding of ~2e4 terms of size ≤ 1
}

TEST(HighOrder, RotationToL40NearPoles) {
  // D Dᵀ = I (orthogonality) and Y(Rω) = D Y(ω) (what D means, sh_rotation.h), for rotations
  // that keep the pole (tiny angle, 180° flip) and a generic one. Tolerances from the measured
  // growth in sh_rotation.h (2e-14 at l = 30, 4e-12 at l = 60): 1e-10 at l = 40.
  constexpr int L = 40;
  const glm::dmat3 rots[] = {rotation_from_euler_xyz_deg({1e-9, 0, 0}),
                             rotation_from_euler_xyz_deg({180, 0, 0}),
                             rotation_from_euler_xyz_deg({33, -71, 128})};
  for (const auto& R : rots) {
    const ShRotation D(R, L);
    double orth = 0;
    for (int l = 0; l <= L; ++l)
      for (int a = -l; a <= l; ++a)
        for (int b = -l; b <= l; ++b) {
          double s = 0;
          for (int c = -l; c <= l; ++c) s += D.element(l, a, c) * D.element(l, b, c);
          ASSERT_TRUE(std::isfinite(s));
          orth = std::max(orth, std::abs(s - (a == b)));
        }
    EXPECT_LT(orth, 1e-10);
    for (const auto& w : pole_directions()) {
      const auto yw = eval_sh(L, w), yrw = eval_sh(L, R * w);
      std::vector<double> dy(yw.size());
      D.apply(yw.data(), dy.data());
      EXPECT_LT(max_abs_difference(dy.data(), yrw.data(), dy.size()), 1e-9) << "w.z=" << w.z;
    }
  }
}

TEST(Ringing, NegativeOrder2IrradianceOfUnitSun) {
  // E(t) = 3/32 + t/2 + 15t²/32 (A_l and Y_l0 in closed form), min −19/480 = −0.0396 at t = −8/15.
  const glm::dvec3 d(0, 0, 1);
  const auto E = to_irradiance(sun_sky_coeffs(2, 0.0, 1.0, d), 2);
  const double t = -8.0 / 15.0;
  EXPECT_NEAR(eval_sh_sum(2, E.data(), {std::sqrt(1 - t * t), 0, t}), -19.0 / 480.0, 1e-14);
  EXPECT_NEAR(-19.0 / 480.0, -0.0396, 5e-5);
  // The sky lifts it by π·s: negative exactly when P/(π s) > 480/19 = 25.26.
  auto dirs = fibonacci_sphere(4000);
  dirs.push_back({std::sqrt(1 - t * t), 0, t});
  EXPECT_GE(min_over_directions(
                to_irradiance(sun_sky_coeffs(2, 1.0, 25.0 * std::numbers::pi, d), 2), 2, dirs),
            0);
  EXPECT_LT(min_over_directions(
                to_irradiance(sun_sky_coeffs(2, 1.0, 25.6 * std::numbers::pi, d), 2), 2, dirs),
            0);
}

TEST(Ringing, WindowsRemoveNegativityAtAMeasuredCost) {
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.2, -0.4, 0.9));
  auto dirs = fibonacci_sphere(3000);
  dirs.push_back(-d);
  const double P = 1e5 * std::numbers::pi;  // a sun 1e5 times the sky
  const auto E = to_irradiance(sun_sky_coeffs(2, 1.0, P, d), 2);
  std::vector<double> exact(dirs.size());
  for (size_t i = 0; i < dirs.size(); ++i)
    exact[i] = std::numbers::pi + P * std::max(0.0, glm::dot(dirs[i], d));
  auto cost = [&](const std::vector<double>& c) {
    std::vector<double> a(dirs.size());
    for (size_t i = 0; i < dirs.size(); ++i) a[i] = eval_sh_sum(2, c.data(), dirs[i]);
    return relative_rms_error(a, exact);
  };
  ASSERT_LT(min_over_directions(E, 2, dirs), 0);
  const double h = dering_hann_width(E, 2, dirs);
  const auto Ed = windowed(E, 2, ShWindow::Hann, h);
  EXPECT_GE(min_over_directions(Ed, 2, dirs), 0);
  const double c0 = cost(E), cd = cost(Ed);
  std::printf(
      "[stability] order-2 irradiance, sun/sky 1e5: error %.4f unwindowed, %.4f deringed (Hann "
      "width %.4f)\n",
      c0, cd, h);
  EXPECT_GT(cd, c0);  // removing the lobe is not free
  for (ShWindow w : {ShWindow::Hann, ShWindow::Lanczos, ShWindow::Regularized}) {
    const auto Ew = windowed(E, 2, w, default_sh_window_param(w, 2));
    std::printf("[stability]   %-11s min %.5f (of peak), error %.4f\n", sh_window_name(w),
                min_over_directions(Ew, 2, dirs) / (std::numbers::pi + P), cost(Ew));
    for (double v : Ew) ASSERT_TRUE(std::isfinite(v));
  }
}

}  // namespace
}  // namespace prt
