// prtlab/glossy/glossy_transfer.h — the per-vertex transfer matrix of a glossy vertex and the
// run-time shading that uses it (the GLSL in glossy/shaders/ mirrors the CPU functions here).
//
// References
//   [Sloan02]  P.-P. Sloan, J. Kautz, J. Snyder, SIGGRAPH 2002, §6 (transfer matrices: source
//              radiance → transferred incident radiance; glossy kernel evaluated at R).
//   [pbrt-v2]  M. Pharr, G. Humphreys, pbrt-v2 src/integrators/glossyprt.cpp and core/sh.cpp
//              (SHComputeTransferMatrix: M_jk = ∫ V Y_j Y_k dω by Monte Carlo).
//
// Transfer matrix (K = (N+1)² coefficients, row j, column k; glossy/phong_lobe.h says why the
// cosine is here and not in the lobe):
//   unshadowed  M_jk = ∫ max(0, n·ω) Y_j(ω) Y_k(ω) dω
//   shadowed    M_jk = ∫ V(x, ω) max(0, n·ω) Y_j(ω) Y_k(ω) dω
// ≈ w Σ_i V_i max(0, n·ω_i) Y_j(ω_i) Y_k(ω_i) over the SampleSet (w = 4π/N), the same samples
// and VertexVisibility as the diffuse parts (transfer/lesson.h), accumulated in double.
// M is symmetric (computed for j ≤ k and mirrored) and purely geometric: no albedo, no 1/π
// (ρ_s and the BRDF normalisation are in the lobe). Its row 0 is the diffuse transfer without
// ρ/π: T_k = (ρ/π) √(4π) M_0k (a test). Truncating to order N' < N is taking the leading
// (N'+1)² block: M_jk does not depend on the order it was computed at.
//
// Run time, per vertex and colour channel c (light L_kc from project_light, [K, 3]):
//   transferred incident radiance  L'_jc = Σ_k M_jk L_kc           (the lesson's glossy_apply:
//                                                                   the student's bonus; the
//                                                                   framework has no copy)
//   reflected view direction        R = 2(n·ω_o) n − ω_o            (ω_o: towards the eye)
//   outgoing radiance               B_c = Σ_l Ĝ_l Σ_m L'_lm,c Y_lm(R)   (glossy_shade)
// which equals ∫ G_N(R·ω) V max(0, n·ω) L_N(ω) dω exactly (G_N, L_N: the order-N truncations
// of the lobe and the light): the only errors are the sampler's and the truncation's.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "envmap/envmap.h"
#include "glossy/phong_lobe.h"
#include "transfer/lesson.h"
#include "visibility/visibility.h"

namespace prt {

/// M (samples.coeffs² entries, row-major M[j*K + k]) of an unshadowed vertex; overwrites M.
/// v.normal unit; v.albedo is not used (see above).
void glossy_matrix_unshadowed(const TransferVertex& v, const SampleSet& samples, double* M);

/// The same with V_i = 0 where vis.occluded[i] != 0. A vertex nothing occludes (on a convex
/// object) gets exactly the unshadowed matrix, bit for bit (a test).
void glossy_matrix_shadowed(const TransferVertex& v, const SampleSet& samples,
                            const VertexVisibility& vis, double* M);

/// The lesson's M·l (Lesson::glossy_apply, transfer/lesson_table.h): out[j*3 + c] =
/// Σ_k M[j*coeffs + k] · light_rgb[k*3 + c] for one vertex's coeffs × coeffs matrix.
using GlossyApplyFn =
    std::function<void(const float* M, int coeffs, const double* light_rgb, double* out)>;

/// The leading coeffs × coeffs block of a stored matrix M [stride × stride] (coeffs ≤ stride),
/// contiguous, as GlossyApplyFn takes it: truncating M to a lower order.
std::vector<float> leading_block(const float* M, int stride, int coeffs);

/// R = 2(n·ω_o) n − ω_o for unit n and ω_o (ω_o points from the surface towards the eye).
glm::dvec3 reflect_view(const glm::dvec3& n, const glm::dvec3& view);

/// B_c = Σ_{l ≤ order} Ĝ_l Σ_m L'[sh_index(l, m)*3 + c] · Y_lm(R). order ≤ lobe.order().
glm::dvec3 glossy_shade(const GlossyLobe& lobe, int order, const double* transferred,
                        const glm::dvec3& R);

/// apply (M's leading block at `order`, the light) then glossy_shade at R = reflect_view(n, view):
/// one vertex's radiance. The CPU paths pass the lesson's glossy_apply, so a student's bonus
/// shows wherever a glossy vertex is shaded on the CPU.
glm::dvec3 glossy_radiance(const GlossyLobe& lobe, const GlossyApplyFn& apply, const float* M,
                           int stride, int order, const double* light, const glm::dvec3& n,
                           const glm::dvec3& view);

/// The slow, obvious path the matrix path is tested against (no SH in the light transport):
///   B = Σ_texels lobe(R·ω_t) · V(x, ω_t) · max(0, n·ω_t) · L(ω_t) · ΔΩ_t
/// over every texel of env (EnvMap::texel). vis = null: V = 1; otherwise a ray from `origin`
/// (e.g. Visibility::vertex_origin) for every texel above the horizon. lobe: G(t), t = R·ω.
glm::dvec3 brute_force_glossy(const EnvMap& env, const std::function<double(double)>& lobe,
                              const glm::dvec3& n, const glm::dvec3& R, const Visibility* vis,
                              const glm::dvec3& origin);

}  // namespace prt
