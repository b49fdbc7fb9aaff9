// prtlab/analysis/analytic_envmap.h — radiance functions whose SH coefficients are known in
// closed form: the exact answers the convergence sweeps measure against.
//
// References
//   [Abramowitz64] M. Abramowitz, I. Stegun, "Handbook of Mathematical Functions", 1964 —
//                  eq. 10.2.5 (series of the modified spherical Bessel function i_l) and
//                  eq. 10.2.36-ish integral form ∫_{-1}^{1} e^{κt} P_l(t) dt = 2 i_l(κ).
//   [Sloan08]      P.-P. Sloan, "Stupid SH Tricks", GDC 2008 — a zonal function turned to an
//                  axis d: f_lm = √(4π/(2l+1)) z_l Y_lm(d) (sh/sh_irradiance.h zonal_rotate).
//
// Two functions, both white (R = G = B), both ≥ 0:
//   * band-limited  L(ω) = c₀ + Σ_{0<k<9} a_k Y_k(ω): a degree-2 polynomial in (x, y, z); its
//     projection onto order ≥ 2 is exactly (√(4π)·c₀ + a₀, a_1 … a_8, 0, …). The quadrature
//     error of a texel sum is then pure discretisation error (no truncation mixed in).
//   * von Mises–Fisher lobe  L(ω) = base + amp · e^{κ(ω·d − 1)}: smooth but not band-limited
//     (a soft "sun" of angular width ≈ 1/√κ rad). Its zonal coefficients about d are
//     z_l = 2π √((2l+1)/(4π)) · amp · e^{−κ} · 2 i_l(κ)   (+ base·√(4π) at l = 0).
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "envmap/procedural_envmap.h"

namespace prt {

/// e^{−x} i_l(x), the exponentially scaled modified spherical Bessel function of the first
/// kind, by its power series [Abramowitz64, 10.2.5] (accurate to ~1e-14 relative for
/// 0 ≤ x ≤ 50, l ≤ 40; InputError field "kappa" outside 0 ≤ x ≤ 200).
double scaled_spherical_bessel_i(int l, double x);

/// The band-limited test function with fixed, hand-chosen coefficients (analytic_envmap.cpp):
/// positive everywhere (c₀ = 1 dominates Σ|a_k|·max|Y_k| ≈ 0.82).
struct BandLimitedLight {
  double c0 = 1.0;
  double a[9] = {0, 0.35, -0.20, 0.25, 0.15, -0.10, 0.20, 0.12, -0.18};
  RadianceFn radiance() const;
  /// Its exact SH coefficients up to `order` (one channel; all channels are equal).
  std::vector<double> coeffs(int order) const;
};

/// The vMF lobe above. kappa ≥ 0, amp ≥ 0, base ≥ 0, axis unit.
struct VmfLight {
  double kappa = 8.0, amp = 4.0, base = 0.2;
  glm::dvec3 axis{0.36, 0.80, -0.48};  ///< normalised in radiance()/coeffs()
  RadianceFn radiance() const;
  std::vector<double> coeffs(int order) const;
};

}  // namespace prt
