// prtlab/analysis/irradiance_compare.h — irradiance environment maps against the exact
// irradiance: the lecture's "9 numbers are enough" figure, measured on our envmaps.
//
// References
//   [RH01a] R. Ramamoorthi, P. Hanrahan, "An Efficient Representation for Irradiance Environment
//           Maps", SIGGRAPH 2001 — E_lm = A_l L_lm (sh/sh_irradiance.h).
//
// Exact irradiance (no SH at all), by brute force over every texel of the map:
//     E(n) = Σ_t L(ω_t) · max(0, n·ω_t) · ΔΩ_t          (irradiance: no 1/π, no albedo)
// The SH estimate of order N uses the same texels: L_lm by texel quadrature (project_envmap),
// then E_N(n) = Σ_{l≤N} A_l L_lm Y_lm(n). The two share every quadrature error, so their
// difference is the truncation of the clamped-cosine series alone.
// Error measure: relative RMS over the normals of the luminance,
//     ε_N = √(Σ_n (E_N(n) − E(n))²) / √(Σ_n E(n)²)          (luminance of RGB, Rec. 709)
// and the worst relative error max_n |E_N − E| / mean E.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "envmap/envmap.h"

namespace prt {

/// E(n) for every normal (unit), RGB, parallel over normals. Cost: texels × normals.
std::vector<glm::dvec3> exact_irradiance(const EnvMap& env, const std::vector<glm::dvec3>& normals);

/// E_N(n) for every normal from radiance coefficients light[k*3+c] of order ≥ N.
std::vector<glm::dvec3> sh_irradiance(const std::vector<double>& light, int light_order, int order,
                                      const std::vector<glm::dvec3>& normals);

struct IrradianceError {
  int order = 0;
  double rel_rms = 0;         ///< ε_N above
  double max_rel = 0;         ///< max |E_N − E| / mean E (luminance)
  double min_irradiance = 0;  ///< min luminance of E_N over the normals (negative = ringing)
};

/// ε_N etc. for N = 0 … max_order. exact: from exact_irradiance on the same normals.
std::vector<IrradianceError> irradiance_errors(const std::vector<double>& light, int light_order,
                                               const std::vector<glm::dvec3>& exact,
                                               const std::vector<glm::dvec3>& normals,
                                               int max_order);

}  // namespace prt
