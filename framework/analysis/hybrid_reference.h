// prtlab/analysis/hybrid_reference.h — the hybrid's shading on the CPU, per pixel, with exact
// visibility: what the renderer's shadow-mapped frame is checked against, and what the report
// compares with the brute-force truth (analysis/pixel_reference.h).
//
//   B(x) = Σ_k T_k(x) R_k  +  Σ_j (ρ/π) E_j V_j(x) max(0, n·ω_j)            (docs/hybrid.md)
//
// with everything but V_j interpolated from the vertices, as the renderer does (light_pixels).
//
// R is the SH projection of the residual envmap (DIR/light_residual.npy), T the transfer
// interpolated over the hit triangle as in prt_pixels, (ω_j, E_j) the extracted lights
// (lights/light_extraction.h). V_j comes from shadow rays from the pixel's offset origin
// (Visibility::offset_origin): with rays_per_light = 1 one ray towards ω_j — the hard shadow
// of a delta light; with more, rays towards a fixed spiral of points over the light's disc
// (angular_radius about ω_j), V_j = the unoccluded fraction — the penumbra of a disc light,
// which the renderer's PCF approximates.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "analysis/pixel_reference.h"
#include "lights/light_extraction.h"

namespace prt {

/// What a hybrid frame shows (the viewer's toggle): PRT of the full light, PRT of the residual
/// plus the lights, or the lights alone.
enum class HybridMode { PrtOnly, Hybrid, LightsOnly };
const char* to_string(HybridMode m);  ///< "prt", "hybrid", "lights"
bool parse_hybrid_mode(const std::string& name, HybridMode* out);

/// V_j per pixel and light, row-major [pixel][light]: 1 for pixels not hit (unused). vis = null:
/// every light visible (the unshadowed hybrid). rays_per_light ≥ 1 (above). Traced at every hit
/// pixel, also where the pixel's normal faces away from ω_j: the cosine light_pixels weights V_j
/// with is interpolated from the vertices and may be positive there.
std::vector<double> light_visibility(const std::vector<PixelSurface>& px,
                                     const std::vector<ExtractedLight>& lights,
                                     const Visibility* vis, int rays_per_light = 1);

/// The lights' share per pixel (0 where nothing was hit), shaded as the renderer's Hybrid and
/// Lights variants do (render/shaders/prt_mesh_surface.glsl): the unshadowed part per vertex,
/// ρ_k max(0, n_k·ω_j) with n_k the unit vertex normal and ρ_k the vertex albedo (Gouraud, like
/// the PRT term), interpolated over the hit triangle with the pixel's barycentrics; only V_j is
/// per pixel:  Σ_j (E_j/π) V_j Σ_k w_k ρ_k max(0, n_k·ω_j). albedo: per vertex. visibility from
/// light_visibility (empty: all visible).
std::vector<glm::dvec3> light_pixels(const std::vector<PixelSurface>& px, const Mesh& mesh,
                                     const std::vector<double>& albedo,
                                     const std::vector<ExtractedLight>& lights,
                                     const std::vector<double>& visibility = {});

/// The hybrid per pixel: prt_pixels(px, mesh, transfer, coeffs, residual_light, order) +
/// light_pixels(px, mesh, albedo, lights, light_visibility(px, lights, vis, rays_per_light)).
std::vector<glm::dvec3> hybrid_pixels(const std::vector<PixelSurface>& px, const Mesh& mesh,
                                      const std::vector<double>& albedo,
                                      const std::vector<double>& transfer, int coeffs,
                                      const std::vector<double>& residual_light, int order,
                                      const std::vector<ExtractedLight>& lights,
                                      const Visibility* vis, int rays_per_light = 1);

}  // namespace prt
