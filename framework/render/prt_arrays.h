// prtlab/render/prt_arrays.h — what precompute wrote, as the renderer needs it.
//
//   DIR/light.npy            [K, 3] float64 (or float32): light coefficients L_{k,c}
//   DIR/transfer_<mode>.npy  [V, K] float32 (or float64): per-vertex transfer T_{v,k}
// K must be a square (N+1)² and the same in both; V must equal the scene mesh's vertex count
// (the arrays follow build_scene_mesh's vertex order). Every mismatch is an InputError naming
// the file and "shape", with both numbers and what to do ("re-run prtlab precompute").
// Values must be finite and within kMaxArrayMagnitude = 1e16 (core/limits.h) — NaN, Inf or a
// light of 1e308 → InputError with the first bad index. DIR must be one generation of
// precompute (prtdir/prt_dir.h): meta.json lists both files with their SHA-256, and its scene
// keys match the scene's (a moved object or a new envmap is refused with a message that says
// which and to re-run precompute).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>

#include "glossy/glossy_arrays.h"
#include "lights/light_extraction.h"
#include "prtdir/prt_dir.h"

namespace prt {

struct PrtArrays {
  std::vector<float> transfer;  ///< V*K, row-major
  std::vector<double> light;    ///< K*3, row-major, unrotated
  size_t vertices = 0;
  int coeffs = 0;  ///< K
  std::string transfer_file, light_file;
};

/// Open DIR as a generation (checking the two files and `keys`), load DIR/light.npy and
/// DIR/transfer_<mode>.npy and check them against each other and against expected_vertices
/// (the scene mesh).
PrtArrays load_prt_arrays(const std::string& dir, const std::string& mode, size_t expected_vertices,
                          const SceneKeys& keys);

/// The hybrid's arrays (docs/hybrid.md): DIR/lights.npy [k, 7] (precompute.h lights_array) and
/// DIR/light_residual.npy [K, 3], verified as part of DIR's generation like the others.
struct HybridArrays {
  std::vector<ExtractedLight> lights;  ///< brightest first, unrotated
  std::vector<double> residual;        ///< [K, 3]
  std::string source;                  ///< DIR/lights.npy, for messages
  std::string note;                    ///< meta.json's word when DIR has none
};
/// nullopt-like empty result (lights and residual empty, note = meta.json's stage note, e.g.
/// "skipped: no lights extracted") when the generation lists no lights.npy; InputError for a
/// bad shape, a residual whose K is not `coeffs`, or a non-finite value.
HybridArrays load_hybrid_arrays(const std::string& dir, int coeffs, const SceneKeys& keys);

/// Everything `prtlab render` binds, read from ONE generation of DIR (read_one_generation):
/// the diffuse pair of load_prt_arrays, the glossy arrays of glossy/glossy_arrays.h (scenes with
/// glossy materials only: DIR/glossy_vertices.npy and transfer_glossy_<mode>.npy, verified as
/// the others) and, with `hybrid`, the arrays of load_hybrid_arrays. Each loader opened DIR on
/// its own, so a precompute publishing between two of them gave the renderer arrays of two
/// generations — of the same shapes, so no check saw it. `after_diffuse` (tests: a publish
/// there is the race made certain) is called once the diffuse pair is read, on each reading.
struct RenderArrays {
  PrtArrays prt;
  GlossyRenderArrays glossy;  ///< empty without glossy materials
  HybridArrays hybrid;        ///< empty unless `hybrid` (and then its note when DIR has none)
};
RenderArrays load_render_arrays(const std::string& dir, const std::string& mode, const Scene& scene,
                                const Mesh& mesh, const SceneKeys& keys, bool hybrid,
                                const std::function<void()>& after_diffuse = {});

/// Check an in-memory pair (tests build analytic ones): shapes, squares, finiteness.
void validate_prt_arrays(const PrtArrays& a, size_t expected_vertices);

/// How the light [K, 3] (K = (order+1)²) is turned by R (the environment turned by R,
/// sh/sh_rotation.h's convention); in and out may alias. The CLI passes the lesson's
/// (transfer/light_rotation.h: bands 1–2 by Part 6); empty: ShRotation for every band.
using LightRotation =
    std::function<void(const glm::dmat3& R, int order, const double* in, double* out)>;

/// The light rotated by R as float32 [K, 3] for the GPU. R = identity returns it unchanged.
std::vector<float> rotated_light_f32(const PrtArrays& a, const glm::dmat3& R,
                                     const LightRotation& rotate = {});

}  // namespace prt
