// prtlab/sh/sh_irradiance.h — convolution with the clamped cosine: SH irradiance.
//
// References
//   [RH01a] R. Ramamoorthi, P. Hanrahan, "An Efficient Representation for Irradiance Environment
//           Maps", SIGGRAPH 2001 — eq. 7–9 (E_lm = A_l L_lm and the closed form of A_l),
//           eq. 12–13 (the quadratic form nᵀMn and its constants c1..c5).
//   [RH01b] R. Ramamoorthi, P. Hanrahan, "On the relationship between radiance and irradiance:
//           determining the illumination from images of a convex Lambertian object", JOSA A 18
//           (2001) — the derivation of A_l.
//   [Sloan08] P.-P. Sloan, "Stupid Spherical Harmonics (SH) Tricks", GDC 2008 — zonal
//           harmonics: rotating a zonal function to an axis, f_lm = √(4π/(2l+1)) z_l Y_lm(d).
//
// Irradiance E(n) = ∫ L(ω) max(0, n·ω) dω (no 1/π, no albedo: outgoing diffuse radiance is
// (ρ/π)·E). SH basis and index as in sh.h (z-up, CS phase).
//   A_l = 2π ∫_0^1 t P_l(t) dt:  A_0 = π, A_1 = 2π/3, A_l = 0 for odd l > 1, and for even l ≥ 2
//   A_l = 2π (−1)^{l/2−1} / ((l+2)(l−1)) · l! / (2^l ((l/2)!)²)   [RH01a, eq. 9]
// (A_2 = π/4, A_4 = −π/24, A_6 = π/64). The binomial ratio is built by its own recurrence
// C(l, l/2)/2^l = C(l−2, l/2−1)/2^{l−2} · (l−1)/l, so no factorial is formed at any l.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace prt {

/// A_l, the factor with E_lm = A_l · L_lm (any l ≥ 0).
double clamped_cosine_factor(int l);
/// z_l, the zonal SH coefficients of max(0, cosθ) itself: z_l = √((2l+1)/(4π)) · A_l.
double clamped_cosine_zonal(int l);

/// E[k*channels + c] = A_l · L[k*channels + c] for k < sh_count(order). E == L is allowed.
void irradiance_coeffs(const double* L, int order, double* E, int channels = 1);

/// E(n) = Σ_k E_k Y_k(n) for E from irradiance_coeffs (n unit).
double eval_irradiance(const double* E, int order, const glm::dvec3& n);

/// The 4×4 symmetric M of [RH01a, eq. 12] for one channel, so that E(n) = (n,1)ᵀ M (n,1).
/// Input: the 9 radiance coefficients L_k (k < 9, CS phase as in sh.h, stride between
/// successive k: 1 for one channel, 3 for interleaved RGB). [RH01a]'s basis has no CS phase:
/// its L_1^{±1} and L_2^{±1} are the negatives of ours, which the function accounts for.
glm::dmat4 irradiance_matrix(const double* L, int stride = 1);

/// [RH01a, eq. 13]'s constants, c1 = √(15π)/16, c2 = √(3π)/6, c3 = 3√(5π)/16, c4 = √π/2,
/// c5 = √(5π)/16 — written in this form, tested against their decimal values.
struct IrradianceMatrixConstants {
  double c1, c2, c3, c4, c5;
};
IrradianceMatrixConstants irradiance_matrix_constants();

/// (n,1)ᵀ M (n,1).
double eval_irradiance_matrix(const glm::dmat4& M, const glm::dvec3& n);

/// Coefficients of the zonal function Σ_l zonal[l] Y_l^0 (symmetric about +Z) turned so that
/// its axis points along dir (unit): out[sh_index(l, m)] = √(4π/(2l+1)) · zonal[l] · Y_lm(dir)
/// [Sloan08, §zonal harmonics]. zonal has order+1 entries, out sh_count(order).
void zonal_rotate(const double* zonal, int order, const glm::dvec3& dir, double* out);

}  // namespace prt
