// prtlab/glossy/phong_lobe.h — the glossy BRDF: a normalised Phong lobe about the reflected
// view direction, projected once per material into zonal SH coefficients.
//
// References
//   [Sloan02]  P.-P. Sloan, J. Kautz, J. Snyder, "Precomputed Radiance Transfer for Real-Time
//              Rendering in Dynamic, Low-Frequency Lighting Environments", SIGGRAPH 2002, §6
//              (glossy transfer: B = (G ∗ L')(R) with a kernel G circularly symmetric about R).
//   [RH02]     R. Ramamoorthi, P. Hanrahan, "Frequency Space Environment Map Rendering",
//              SIGGRAPH 2002, §3 (Phong as a zonal filter about R; Λ_l·ρ̂_l ≈ exp(−l²/2s)).
//   [Lafortune94] E. Lafortune, Y. Willems, "Using the Modified Phong Reflectance Model for
//              Physically Based Rendering", KU Leuven CW197, 1994 (the (s+2)/(2π) normalisation).
//   [Sloan08]  P.-P. Sloan, "Stupid SH Tricks", GDC 2008 (zonal convolution and rotation).
//
// The model, and where the cosine and the normalisation live (docs/glossy.md has the picture):
//   BRDF      f(ω_o, ω) = ρ_s · (s+2)/(2π) · max(0, R·ω)^s,   R = 2(n·ω_o)n − ω_o   (1/sr)
//   radiance  B(ω_o)    = ∫ f(ω_o, ω) · V(x, ω) · max(0, n·ω) · L(ω) dω
//   * V and the cosine max(0, n·ω) are inside the transfer matrix M (glossy_transfer.h):
//     L'(ω) = V(x, ω) max(0, n·ω) L(ω) is the "transferred incident radiance" [Sloan02, §6].
//   * ρ_s and the normalisation are inside the lobe G(t) = ρ_s (s+2)/(2π) max(0, t)^s, t = R·ω,
//     a zonal function about R. Nothing else multiplies: B = ∫ G(R·ω) L'(ω) dω.
//   * (s+2)/(2π) is the modified Phong of [Lafortune94]: at R = n the directional albedo
//     ∫ G(n·ω) max(0, n·ω) dω is exactly ρ_s, and smaller for other views, so ρ_s < 1 never
//     creates energy; at s = 0 and R = n the lobe is exactly Lambert's ρ_s/π on the upper
//     hemisphere (test_glossy RoughLimit). [RH02]'s reflection-map filter uses (s+1)/(2π)
//     instead (∫ lobe dω = 1, no cosine anywhere); the two differ by the factor (s+2)/(s+1).
//
// Zonal coefficients (about +Z, Y_l^0(t) = √((2l+1)/4π) P_l(t)):
//   G_l = 2π ∫_{−1}^{1} G(t) Y_l^0(t) dt = ρ_s (s+2) √((2l+1)/4π) · I_l(s),
//   I_l(s) = ∫_0^1 t^s P_l(t) dt:  I_0 = 1/(s+1), I_1 = 1/(s+2),
//                                  I_l = (s − l + 2)/(s + l + 1) · I_{l−2}        (Note [1])
// and the convolution factor the renderer needs (Funk–Hecke: (G ∗ F)_lm = Ĝ_l F_lm) [Sloan08]
//   Ĝ_l = √(4π/(2l+1)) · G_l = 2π ρ_s (s+2)/(2π) · I_l(s) = ρ_s (s+2) I_l(s)
// so that B(R) = Σ_l Ĝ_l Σ_m L'_lm Y_lm(R). Ĝ_l plays the role A_l plays for the cosine
// (sh/sh_irradiance.h): for s = 1, Ĝ_l = (3ρ_s/2π)·A_l (a test).
//
// Note [1]: the recurrence is exact for every real s ≥ 0 (it terminates to exact zeros for even
// s and even l > s, as it must: t^s is then an even polynomial of degree s). It involves only
// ratios of O(l + s), so it neither overflows nor cancels (no factorials). It is checked against
// Gauss–Legendre quadrature of the definition (project_zonal_quadrature, the slow path) in the
// tests; for large s, Ĝ_l/ρ_s approaches exp(−l²/(2s)) [RH02, eq. 10] (also a test).
#pragma once

#include <functional>
#include <vector>

namespace prt {

/// Largest exponent accepted: beyond it the lobe is narrower than any SH order resolves
/// (Ĝ_l ≈ exp(−l²/2s) ≈ 1 for every l ≤ 100) and the scene most likely holds a typo.
constexpr double kMaxPhongExponent = 1e5;

/// A glossy material's lobe, projected to a given order (one per material, shared by all its
/// vertices). Build with make_phong_lobe / make_lambert_lobe.
struct GlossyLobe {
  double albedo = 0;            ///< ρ_s in [0, 1)
  double exponent = 0;          ///< s ≥ 0 (Phong); −1 marks the Lambert lobe
  std::vector<double> zonal;    ///< G_l, l = 0 … order (about +Z)
  std::vector<double> factors;  ///< Ĝ_l = √(4π/(2l+1)) G_l: what the shader multiplies by
  int order() const { return static_cast<int>(zonal.size()) - 1; }
};

/// I_l(s) = ∫_0^1 t^s P_l(t) dt by the recurrence above. l ≥ 0, s ≥ 0.
double phong_moment(int l, double s);

/// The Phong lobe of albedo ρ_s ∈ [0, 1) and exponent s ∈ [0, kMaxPhongExponent], to order
/// ≥ 0. Bad values: InputError("", "albedo" | "exponent", …) — callers with a file rethrow
/// with their own field path (the scene parser does).
GlossyLobe make_phong_lobe(double albedo, double exponent, int order);

/// The Lambertian BRDF ρ/π written as a lobe: a constant over the whole sphere, G_0 = ρ√(4π)/π,
/// G_l = 0 for l > 0. With the same M it gives exactly the diffuse transfer's radiance
/// Σ_k T_k L_k (lesson.h), whatever R is: the cosine is in M, ρ/π in the lobe (a test).
GlossyLobe make_lambert_lobe(double albedo, int order);

/// G(t) = ρ_s (s+2)/(2π) max(0, t)^s, the lobe itself (t = R·ω ∈ [−1, 1]); 0^0 = 1.
double eval_phong_lobe(double albedo, double exponent, double t);

/// The order-N truncation G_N(t) = Σ_{l ≤ N} G_l Y_l^0(t): the function the SH path
/// actually convolves with (brute-force comparisons use it to isolate the Monte Carlo error).
double eval_lobe_truncated(const GlossyLobe& lobe, double t);

/// The slow, obvious path: G_l = 2π √((2l+1)/4π) ∫_{−1}^{1} g(t) P_l(t) dt for l ≤ order by
/// Gauss–Legendre quadrature with `nodes` points on each of [−1, 0] and [0, 1] (split so that
/// a kink at t = 0, like max(0, t)^s, lies on a panel edge).
std::vector<double> project_zonal_quadrature(const std::function<double(double)>& g, int order,
                                             int nodes);

/// P_l(t), the Legendre polynomial, by Bonnet's recurrence (|t| ≤ 1).
double legendre_p(int l, double t);

}  // namespace prt
