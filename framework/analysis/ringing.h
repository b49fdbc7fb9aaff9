// prtlab/analysis/ringing.h — negative lobes of truncated SH under a strong sun, and what the
// windows of sh/sh_window.h (plus Sloan's deringing) cost to remove them.
//
// References
//   [Sloan17] P.-P. Sloan, "Deringing Spherical Harmonics", SIGGRAPH Asia 2017 Technical Briefs:
//             choose the window width as the largest that keeps the reconstruction ≥ 0;
//             Filament's cmgen finds it by bisection, as here.
//   [RH01a]   R. Ramamoorthi, P. Hanrahan, SIGGRAPH 2001 (E_lm = A_l L_lm).
//
// The test light (one channel, analytic, no texels):  a uniform sky of radiance s plus a
// directional sun (a delta) of irradiance P at normal incidence, towards d:
//     L_lm = s·√(4π)·δ_l0 + P·Y_lm(d)
//     exact irradiance E(n) = π s + P·max(0, n·d)
// so the sun/sky ratio r = P/(π s) is the ratio of their irradiances on a surface facing the
// sun. Order-2 irradiance of the bare sun (s = 0, P = 1) along t = n·d is
//     E₂(t) = 3/32 + t/2 + 15t²/32, with minimum −0.0396 at t = −8/15 (= −19/480),
// so with a sky E₂ = π s + P·E₂(t) goes negative once r > 480/19 ≈ 25.3 (tests check both).
// "min over the sphere" is taken over fibonacci_sphere(n) plus the antipode of d (where the
// worst lobe of a zonal function sits for order 2), so it is a slight overestimate of the
// true minimum, never below it.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "sh/sh_window.h"

namespace prt {

/// L_lm of the sky + sun light above (one channel), sh_count(order) entries.
std::vector<double> sun_sky_coeffs(int order, double sky, double sun_irradiance,
                                   const glm::dvec3& dir);

/// min over dirs of Σ_k c_k Y_k(ω), c of the given order.
double min_over_directions(const std::vector<double>& c, int order,
                           const std::vector<glm::dvec3>& dirs);

/// c with band l scaled by A_l (radiance → irradiance).
std::vector<double> to_irradiance(const std::vector<double>& c, int order);

/// c with band l scaled by the window weight w_l(param).
std::vector<double> windowed(const std::vector<double>& c, int order, ShWindow kind, double param);

/// [Sloan17]: the largest Hann width h ∈ [1, h_max] such that the Hann-windowed function is
/// ≥ 0 on dirs, by bisection (40 steps). h_max = 1e3 (≈ no window); returns h_max when the
/// unwindowed function is already non-negative, 1 (band 0 only) when nothing else is —
/// precondition: c₀ ≥ 0, so that band 0 alone is non-negative.
double dering_hann_width(const std::vector<double>& c, int order,
                         const std::vector<glm::dvec3>& dirs);

}  // namespace prt
