// prtlab/transfer/brute_force.h — the slow, obvious path that the PRT result is tested against.
//
// Direct lighting of a diffuse vertex by the environment, with no SH anywhere:
//   B(x) = (ρ/π) Σ_texels L(ω_t) · V(x, ω_t) · max(0, n·ω_t) · ΔΩ_t        (per colour channel)
// over every texel t of the map (EnvMap::texel: centre direction, exact solid angle). V comes
// from the same Visibility (rays from Visibility::vertex_origin, visibility.h); vis = null gives
// the unshadowed integral (V = 1). Cost: texels × vertices rays — for tests on a few vertices and
// small maps.
//
// The PRT radiance Σ_k T_k L_k equals this when L is band-limited to the SH order (then the
// projection of the transfer function onto the light's span is exact), up to the Monte Carlo
// error of T and the texel quadrature error here.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "envmap/envmap.h"
#include "mesh/mesh.h"
#include "visibility/visibility.h"

namespace prt {

/// B(x_v) as above, for each v in vertices. albedo: ρ per mesh vertex.
std::vector<glm::dvec3> brute_force_radiance(const Mesh& mesh, const std::vector<double>& albedo,
                                             const EnvMap& env, const Visibility* vis,
                                             const std::vector<size_t>& vertices);

/// A surface point for the brute-force sum: where its visibility rays start (already offset,
/// Visibility::offset_origin or vertex_origin), its unit normal n, its albedo ρ.
struct ShadingPoint {
  glm::dvec3 origin{0.0}, normal{0, 1, 0};
  double albedo = 0;
};

/// B(x) as above at arbitrary surface points (e.g. the pixels of analysis/pixel_reference.h),
/// parallel over points; vis = null → V = 1 (origins unused). The vertex overload above is this
/// with origin = vis->vertex_origin(v), n = the normalised mesh normal, ρ = albedo[v].
std::vector<glm::dvec3> brute_force_radiance(const std::vector<ShadingPoint>& points,
                                             const EnvMap& env, const Visibility* vis);

/// Σ_k T[v][k] · L[k][c]: the radiance PRT reconstructs at each vertex (T: V × coeffs row-major,
/// L: coeffs × 3 row-major), the shader's dot products in double.
std::vector<glm::dvec3> prt_radiance(const std::vector<double>& transfer, int coeffs,
                                     const std::vector<double>& light);

}  // namespace prt
