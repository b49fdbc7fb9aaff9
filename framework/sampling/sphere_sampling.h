// prtlab/sampling/sphere_sampling.h — deterministic stratified directions on the sphere and
// the hemisphere, with their densities.
//
// References
//   [Shirley97] P. Shirley, K. Chiu, "A Low Distortion Map Between Disk and Square", JGT 2(3)
//               (1997) — equal-area maps; the (cosθ, φ) map below is Archimedes' equal-area
//               cylinder projection.
//   [PBR4] M. Pharr, W. Jakob, G. Humphreys, "Physically Based Rendering", 4th ed., §A.5
//               (SampleUniformSphere, SampleUniformHemisphere, SampleCosineHemisphere /
//               Malley's method, and the matching *PDF functions).
//   [Duff17] T. Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 6(1) (2017).
//
// Stratification: n samples use a rows × cols grid of equal-measure strata in the unit square
// (u1 rows, u2 columns), rows·cols = n exactly, rows = the largest divisor of n that is ≤ √n
// (so a square n gives √n × √n; a prime n degenerates to 1 × n strips — still unbiased, but
// choose square counts). One jittered point per stratum, strata in row-major order, jitter
// (ξ1, ξ2) drawn in that order from Pcg32(seed, stream) with next_double():
//     u1 = (i + ξ1)/rows,  u2 = (j + ξ2)/cols,  then mapped by the warp of each function.
// Every warp below preserves measure up to the stated pdf, so equal squares become equal-area
// (sphere, uniform hemisphere) or equal-projected-area (cosine hemisphere) cells.
//
// Axes: the sphere warp uses +Z as the pole (like sh.h); hemisphere samples are generated
// around +Z and carried to `normal` by [Duff17]'s basis. Directions are unit length.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace prt {

/// The stratum grid used for n samples (see above). n ≥ 1.
struct StrataGrid {
  int rows = 1, cols = 1;
};
StrataGrid strata_grid(size_t n);

/// u ∈ [0,1)² → uniform on the sphere: z = 1 − 2u1, φ = 2πu2 (equal-area cylinder).
glm::dvec3 square_to_uniform_sphere(const glm::dvec2& u);
/// Density of square_to_uniform_sphere() w.r.t. solid angle: 1/(4π).
double uniform_sphere_pdf();

/// u → uniform on the +Z hemisphere: cosθ = max(1 − u1, kMinHemisphereCos), φ = 2πu2.
glm::dvec3 square_to_uniform_hemisphere(const glm::dvec2& u);
/// Density of square_to_uniform_hemisphere(): 1/(2π) (solid angle, on the hemisphere).
double uniform_hemisphere_pdf();

/// u → cosine-weighted on the +Z hemisphere (Malley: uniform disk point √u1·(cos, sin)(2πu2)
/// lifted to the sphere): cosθ = max(√(1 − u1), kMinHemisphereCos).
glm::dvec3 square_to_cosine_hemisphere(const glm::dvec2& u);
/// Density of square_to_cosine_hemisphere(): max(cosθ, 0)/π.
double cosine_hemisphere_pdf(double cos_theta);

/// Hemisphere samples keep cosθ ≥ this, so that n·ω > 0 still holds after the frame change
/// in floating point (its rounding is ~1e-16); the measure it moves (< 1e-9 of the
/// hemisphere) is far below any Monte Carlo tolerance.
constexpr double kMinHemisphereCos = 1e-9;

/// [Duff17]: t, b such that (t, b, n) is a right-handed orthonormal basis; n unit.
void orthonormal_basis(const glm::dvec3& n, glm::dvec3& t, glm::dvec3& b);

/// n stratified uniform directions on the whole sphere (stream kSphereStream).
/// n ≥ 1, else InputError (field "samples").
std::vector<glm::dvec3> sample_sphere_stratified(size_t n, uint64_t seed);

enum class HemisphereDensity { Uniform, Cosine };

/// n stratified directions on the hemisphere around `normal` (unit within 1e-6, renormalised
/// here; else InputError field "normal"), uniform or cosine-weighted (stream kHemisphereStream).
/// Every returned ω satisfies dot(normal, ω) > 0.
std::vector<glm::dvec3> sample_hemisphere_stratified(size_t n, const glm::dvec3& normal,
                                                     uint64_t seed, HemisphereDensity density);

/// The PCG32 streams used above, so that the same seed gives unrelated sets.
constexpr uint64_t kSphereStream = 1;
constexpr uint64_t kHemisphereStream = 2;

}  // namespace prt
