// prtlab/analysis/sh_projection.h — light projection variants the report compares.
//
// The lesson's project_light (lesson.h, Part 1) is one fixed choice: texel quadrature with
// exact solid angles, accumulated in double. The report measures what the other choices cost:
//   * project_envmap(…, Accumulation::Float): the same sum with a float32 accumulator (the
//     terms are formed in double and rounded to float before being added — what a float-only
//     implementation does). With 1e5–1e6 dynamic range each addition loses the small terms
//     against the running sum: the anchored figure is a drift of ~5e-3 relative.
//   * project_envmap_reference: the same terms summed in long double with Kahan compensation —
//     the reference for the float/double comparison (error ≲ 1e-19 relative per term).
//   * project_function_mc: Monte Carlo over the analytic function (no texels at all), plain
//     (i.i.d. uniform directions, error ∝ N^{-1/2}) or stratified (sampling/sphere_sampling.h:
//     one jittered point per equal-area cell, error ∝ N^{-3/4} for smooth integrands).
// Output layout everywhere: out[k*3 + c], k < sh_count(order), c = R, G, B (as lesson.h).
#pragma once

#include <cstdint>
#include <vector>

#include "envmap/envmap.h"
#include "envmap/procedural_envmap.h"

namespace prt {

enum class Accumulation { Float, Double };

/// Σ_texels L_c(ω_t) Y_k(ω_t) ΔΩ_t, accumulated as asked. Parallel over texel blocks, each
/// block summed in the chosen precision and the blocks combined in order (deterministic).
std::vector<double> project_envmap(const EnvMap& env, int order, Accumulation acc = Accumulation::Double);

/// The same sum in long double with Kahan compensation, one thread.
std::vector<double> project_envmap_reference(const EnvMap& env, int order);

enum class MonteCarloKind { Plain, Stratified };
/// (4π/n) Σ_i L(ω_i) Y_k(ω_i) over n uniform sphere directions (seeded PCG32). n ≥ 1.
std::vector<double> project_function_mc(const RadianceFn& fn, int order, size_t n, uint64_t seed,
                                        MonteCarloKind kind);

/// Envmap made by sampling fn at every texel centre (bake_envmap with supersample 1): the
/// texel sum is then exactly the midpoint rule with exact weights.
EnvMap sample_envmap_at_centres(const RadianceFn& fn, EnvLayout layout, int res, const char* name);

}  // namespace prt
