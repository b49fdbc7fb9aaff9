// Tests of the ringing windows: weights by hand from their definitions, band 0 kept, the
// delta-light negative lobe, and parameter errors.
#include "sh/sh_window.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "sh/sh.h"
#include "sh/tests/quadrature.h"

namespace prt {
namespace {

TEST(ShWindow, WeightsByHand) {
  // Hann, h = 3: (1 + cos(πl/3))/2 = 1, 3/4, 1/4, 0.
  EXPECT_DOUBLE_EQ(sh_window_weight(ShWindow::Hann, 0, 3), 1.0);
  EXPECT_DOUBLE_EQ(sh_window_weight(ShWindow::Hann, 1, 3), 0.75);
  EXPECT_DOUBLE_EQ(sh_window_weight(ShWindow::Hann, 2, 3), 0.25);
  EXPECT_EQ(sh_window_weight(ShWindow::Hann, 3, 3), 0.0);
  // Lanczos, h = 3: sin(π/3)/(π/3) = (√3/2)·3/π, sin(2π/3)/(2π/3) = (√3/2)·3/(2π).
  EXPECT_DOUBLE_EQ(sh_window_weight(ShWindow::Lanczos, 1, 3),
                   std::sqrt(3.0) / 2 * 3 / std::numbers::pi);
  EXPECT_DOUBLE_EQ(sh_window_weight(ShWindow::Lanczos, 2, 3),
                   std::sqrt(3.0) / 2 * 3 / (2 * std::numbers::pi));
  EXPECT_EQ(sh_window_weight(ShWindow::Lanczos, 4, 3), 0.0);
  // Regularised, λ = 0.005: l = 2 → 1/(1 + 0.005·4·9) = 1/1.18.
  EXPECT_DOUBLE_EQ(sh_window_weight(ShWindow::Regularized, 2, 0.005), 1.0 / 1.18);
  EXPECT_EQ(sh_window_weight(ShWindow::None, 7, 0), 1.0);
  for (ShWindow k : {ShWindow::Hann, ShWindow::Lanczos, ShWindow::Regularized})
    EXPECT_EQ(sh_window_weight(k, 0, default_sh_window_param(k, 2)), 1.0);
}

/// Minimum / maximum of the order-2 reconstruction of a delta light, windowed:
/// f(t) = Σ_l w_l (2l+1)/(4π) P_l(t), sampled finely in t.
double lobe_ratio(ShWindow kind, double param) {
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i <= 20000; ++i) {
    const double t = -1 + 2.0 * i / 20000;
    double f = 0;
    for (int l = 0; l <= 2; ++l)
      f += sh_window_weight(kind, l, param) * (2 * l + 1) / (4 * std::numbers::pi) *
           test::legendre(l, t);
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  return lo / hi;
}

TEST(ShWindow, ReducesTheNegativeLobeOfADelta) {
  // Unwindowed: (1 + 3t + 5(3t²−1)/2) has its minimum −1.8 at t = −0.2 and peak 9: −0.2.
  EXPECT_NEAR(lobe_ratio(ShWindow::None, 0), -0.2, 1e-7);
  for (ShWindow k : {ShWindow::Hann, ShWindow::Lanczos, ShWindow::Regularized}) {
    const double r = lobe_ratio(k, default_sh_window_param(k, 2));
    EXPECT_GT(r, -0.2) << sh_window_name(k);
  }
}

TEST(ShWindow, ApplyScalesBandsAllChannels) {
  std::vector<double> c(sh_count(3) * 3, 2.0);
  apply_sh_window(c.data(), 3, ShWindow::Hann, 4, 3);
  for (int l = 0; l <= 3; ++l)
    for (int m = -l; m <= l; ++m)
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_DOUBLE_EQ(c[sh_index(l, m) * 3 + ch],
                         2.0 * 0.5 * (1 + std::cos(std::numbers::pi * l / 4)));
}

TEST(ShWindow, BadParametersAndNames) {
  EXPECT_THROW(sh_window_weight(ShWindow::Hann, 1, 0), InputError);
  EXPECT_THROW(sh_window_weight(ShWindow::Lanczos, 1, -2), InputError);
  EXPECT_THROW(sh_window_weight(ShWindow::Regularized, 1, std::nan("")), InputError);
  EXPECT_NO_THROW(sh_window_weight(ShWindow::Regularized, 1, 0));
  EXPECT_EQ(sh_window_from_name("lanczos"), ShWindow::Lanczos);
  EXPECT_EQ(sh_window_from_name(sh_window_name(ShWindow::Regularized)), ShWindow::Regularized);
  EXPECT_THROW(sh_window_from_name("sinc4"), InputError);
}

}  // namespace
}  // namespace prt
