// prtlab/transfer/lesson.h — the student's contract: the parts of PRT the lesson teaches, and
// the types they see. The one place the part signatures are declared.
//
// Two libraries define the parts (namespace prt::parts, at the end of this file): reference/
// (the solution, → prtlab-ref) and assignments/ (the generated stubs students fill in,
// → prtlab). The framework supplies everything else — deterministic sample directions with
// their SH values, visibility from Embree, the parallel loop over vertices, caching, file output
// — and calls the parts through a Lesson value (transfer/lesson_table.h) passed to it.
//
// What a lesson may call (the lesson API, CMake target prtlab::lesson_api): the SH basis
// (sh/sh.h), the envmap's texels (envmap/envmap.h), the cone helper of Part 7
// (lights/cone_texels.h: ConeTexels, angle_between, rgb_luminance), the types of this file,
// PRT_TODO (core/todo.h), glm, the C++ standard library. Nothing that computes a part links: every
// lesson library is also linked alone against the lesson API (target lesson-check-<name>), and
// a call to, say, the framework's SH rotation fails the build with a message naming it.
//
// Where albedo and 1/π live (the same in every mode, so relighting is one dot product):
//   the transfer vector T of a vertex maps light coefficients to *outgoing radiance*:
//       B(x) = Σ_k T_k · L_k        (per colour channel; L from project_light)
//   unshadowed   T_k = (ρ/π) ∫ max(0, n·ω) Y_k(ω) dω                         [Sloan02, eq. 8]
//   shadowed     T_k = (ρ/π) ∫ V(x,ω) max(0, n·ω) Y_k(ω) dω                  [Sloan02, eq. 9]
//   bounce b     T^b_k = (ρ/π) ∫ (1 − V(x,ω)) max(0, n·ω) T^{b−1}_k(hit(x,ω)) dω  [Sloan02, §5]
//   interreflected = shadowed + Σ_{b=1..bounces} T^b
// so ρ/π is inside T (never in the shader) and indirect light stays in SH.
//
// Monte Carlo estimate used by every mode: ∫ f(ω) dω ≈ SampleSet::weight · Σ_i f(ω_i), with
// weight = 4π / N for N stratified uniform sphere samples (the same set for every vertex).
//
// References
//   [Sloan02] P.-P. Sloan, J. Kautz, J. Snyder, "Precomputed Radiance Transfer for Real-Time
//             Rendering in Dynamic, Low-Frequency Lighting Environments", SIGGRAPH 2002.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "envmap/envmap.h"
#include "lights/cone_texels.h"

namespace prt {

/// The sample directions every vertex integrates over, with their basis values precomputed.
struct SampleSet {
  int order = 0;                 ///< max SH degree N
  int coeffs = 1;                ///< (N+1)²
  std::vector<glm::dvec3> dirs;  ///< unit directions, uniform over the whole sphere
  std::vector<double> sh;        ///< dirs.size() × coeffs, row-major: sh[i*coeffs + k] = Y_k(ω_i)
  double weight = 0;             ///< 4π / dirs.size(): solid angle per sample (1/pdf / N)

  size_t count() const { return dirs.size(); }
  const double* sh_of(size_t i) const { return sh.data() + i * static_cast<size_t>(coeffs); }
};

/// The vertex being precomputed (world space). normal is unit length.
struct TransferVertex {
  size_t index = 0;
  glm::dvec3 position{0.0};
  glm::dvec3 normal{0, 1, 0};
  double albedo = 0.8;  ///< ρ in [0, 1)
};

/// What the shadow ray of sample i found: the first triangle hit and the barycentrics (u, v)
/// of the hit point in it (Embree's convention: p = (1−u−v)·p0 + u·p1 + v·p2).
struct SampleHit {
  uint32_t triangle = UINT32_MAX;  ///< UINT32_MAX: the ray escaped (not occluded)
  float u = 0, v = 0;
};

/// Visibility of one vertex's samples, shot by the framework before your code runs.
/// occluded[i] != 0 means the ray towards dirs[i] hit the scene, i.e. V(x, ω_i) = 0.
/// Samples below the horizon (n·ω ≤ 0) are not traced: occluded[i] = 0 and hits[i] escaped.
struct VertexVisibility {
  const uint8_t* occluded = nullptr;  ///< SampleSet::count() entries
  const SampleHit* hits = nullptr;    ///< SampleSet::count() entries (interreflection only)
};

/// The previous bounce's per-vertex transfer on the whole mesh, for interreflection.
class TransferField {
 public:
  /// indices: the mesh's triangles (3 per triangle); transfer: [vertex][coeffs]. Both must
  /// outlive the field and stay where they are (it keeps their data pointers).
  TransferField(const std::vector<uint32_t>& indices, const std::vector<double>& transfer,
                int coeffs)
      : indices_(indices.data()),
        triangles_(indices.size() / 3),
        transfer_(transfer.data()),
        coeffs_(coeffs) {}
  /// out[k] = (1−u−v)·T[i0][k] + u·T[i1][k] + v·T[i2][k] for the hit triangle's vertices.
  /// Precondition: hit.triangle is a hit (not UINT32_MAX, the escaped marker) of this mesh;
  /// otherwise the program stops naming the triangle. Inline: a bounce calls it once per
  /// blocked ray, and a call per ray through another library kept the compiler from
  /// overlapping one ray's loads with the next one's (see TransferSolver::bounce).
  void interpolate(const SampleHit& hit, double* out) const {
    if (hit.triangle >= triangles_) bad_hit(hit);
    const size_t n = static_cast<size_t>(coeffs_);
    const uint32_t* tri = indices_ + 3 * static_cast<size_t>(hit.triangle);
    const double* t0 = transfer_ + tri[0] * n;
    const double* t1 = transfer_ + tri[1] * n;
    const double* t2 = transfer_ + tri[2] * n;
    // Embree's barycentrics: p = (1−u−v)·p0 + u·p1 + v·p2.
    const double u = hit.u, v = hit.v, w = 1.0 - u - v;
    for (size_t k = 0; k < n; ++k) out[k] = w * t0[k] + u * t1[k] + v * t2[k];
  }
  int coeffs() const { return coeffs_; }

 private:
  /// Stops with "interpolate(): triangle T is not a hit (escaped) | out of range (N triangles)".
  [[noreturn]] void bad_hit(const SampleHit& hit) const;

  const uint32_t* indices_;
  size_t triangles_;
  const double* transfer_;
  int coeffs_;
};

// ---- Part 7 (bonus): the brightest compact light, cut out of the environment -------------------
// The hybrid of docs/hybrid.md shadow-maps the brightest compact lights and leaves the rest to
// PRT. Per light, the lesson finds it and splits it off the map (docs/handout.md#part-7):
//   peak   the brightest texel (rgb_luminance) not marked in LightSearch::skip
//   cone   θ_0 = 2√ΔΩ_peak, θ_{n+1} = kConeGrowth·θ_n while θ_n ≤ max_radius; the fill F(θ) is the
//          ring's mean (ConeTexels::fill), the excess X(θ) = Σ_{cone θ} (Y(L) − Y(F(θ))) ΔΩ; the
//          light's cone is the first θ with X(θ) > 0 and |X(kConeGrowth·θ) − X(θ)| ≤ kPlateau·X(θ)
//   power  E_c = Σ_cone (L_c − F_c) ΔΩ, F rounded to float (the value the residual stores)
//   cut    the cone's texels → F: Σ_texels L_res ΔΩ + E = Σ_texels L ΔΩ (energy conserved)
// The framework (lights/light_extraction.h) calls it once per light on the map so far, decides
// which lights to keep (count, threshold) and where to look next (skip).

inline constexpr double kConeGrowth = 1.25;  ///< the cone's radius grows by this factor a step
inline constexpr double kPlateau = 0.02;     ///< the excess changed by less: the light has ended

/// Where Part 7 looks for a light.
struct LightSearch {
  const uint8_t* skip = nullptr;  ///< texel_count() entries; != 0: inside a cone already examined
  double max_radius = 0;          ///< rad, in (0, π/4]: the largest cone that is still compact
};

/// What Part 7 found. The caller passes it as constructed here; left so (peak = kNoTexel) means
/// no peak was searched: what a stub returns, and the framework extracts nothing.
struct FoundLight {
  static constexpr size_t kNoTexel = SIZE_MAX;
  size_t peak = kNoTexel;     ///< the peak texel's index (EnvMap::texel)
  double cone_radius = 0;     ///< rad: the light's cone; 0 = no plateau up to max_radius
  glm::dvec3 power{0.0};      ///< E_c per RGB channel (radiance · sr); cone_radius > 0 only
  glm::dvec3 direction{0.0};  ///< unit: the centroid Σ e_t ω_t of the excess e_t (see the part)
  double angular_radius = 0;  ///< rad: √(2 Σ e_t β_t² / Σ e_t), β_t = angle(ω_t, direction)
};

}  // namespace prt

// ---- The parts: what a lesson library defines ------------------------------------------------
// Declared once, here; defined by the lesson's files (reference/prt/ or assignments/prt/, one
// file per part, docs/handout.md's first table). The framework calls them through a Lesson value
// (transfer/lesson_table.h) that generated code builds from these names. `out` arrays are zeroed
// by the caller; every output is checked for NaN/Inf by the framework (the stage is named).
namespace prt::parts {

/// Part 1. out[k*3 + c] = Σ_texels L_c(ω) · Y_k(ω) · ΔΩ  (k < (order+1)², c = R, G, B).
void project_light(const EnvMap& env, int order, double* out);

/// Part 2. out[k] = unshadowed transfer of the vertex (see above), k < samples.coeffs.
void transfer_unshadowed(const TransferVertex& v, const SampleSet& samples, double* out);

/// Part 3. out[k] = shadowed transfer, using vis.occluded.
void transfer_shadowed(const TransferVertex& v, const SampleSet& samples,
                       const VertexVisibility& vis, double* out);

/// Part 4 (bonus). out[k] = one interreflection bounce T^b from prev = T^{b−1}.
void transfer_bounce(const TransferVertex& v, const SampleSet& samples, const VertexVisibility& vis,
                     const TransferField& prev, double* out);

/// Part 6 (bonus). Rotate the band-1 and band-2 coefficients of one colour channel by the
/// rotation R (the environment turns by R: L'(ω) = L(R⁻¹ω)). in/out have 9 entries; out[0]
/// = in[0] (band 0 does not rotate: the framework keeps in[0], and warns once when out[0]
/// differs).
void rotate_sh_bands12(const glm::dmat3& R, const double* in, double* out);

/// Part 7 (bonus). Find the brightest compact light of env (the map so far: the lights already
/// extracted are cut out of it) and cut it out. residual: env.texel_count() × 3 floats in texel
/// order (EnvMap::texel(i) is residual[3i..3i+2]), on entry env's radiance; on return the light's
/// cone holds its fill and every other texel is unchanged. Not compact (no plateau): light->peak
/// set, cone_radius 0, residual unchanged. See the Part 7 block above and docs/handout.md#part-7.
void extract_light(const EnvMap& env, const LightSearch& search, float* residual,
                   FoundLight* light);

/// Glossy bonus (docs/glossy.md#student-bonus): the transferred incident radiance of a glossy
/// vertex, out[j*3 + c] = Σ_k M[j*coeffs + k] · light_rgb[k*3 + c] for j, k < coeffs (M: the
/// vertex's [coeffs, coeffs] transfer matrix, row-major float32; light_rgb: [coeffs, 3]).
/// Its GLSL twin is prt_glossy_apply in the shader directory's prt_glossy.glsl.
void glossy_apply(const float* M, int coeffs, const double* light_rgb, double* out);

}  // namespace prt::parts
