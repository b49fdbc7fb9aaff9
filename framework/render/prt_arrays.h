// prtlab/render/prt_arrays.h — what precompute wrote, as the renderer needs it.
//
//   DIR/light.npy            [K, 3] float64 (or float32): light coefficients L_{k,c}
//   DIR/transfer_<mode>.npy  [V, K] float32 (or float64): per-vertex transfer T_{v,k}
// K must be a square (N+1)² and the same in both; V must equal the scene mesh's vertex count
// (the arrays follow build_scene_mesh's vertex order). Every mismatch is an InputError naming
// the file and "shape", with both numbers and what to do ("re-run prtlab precompute").
// Values must be finite (NaN/Inf → InputError with the first bad index).
#pragma once

#include <string>
#include <vector>

#include <glm/mat3x3.hpp>

namespace prt {

struct PrtArrays {
  std::vector<float> transfer;  ///< V*K, row-major
  std::vector<double> light;    ///< K*3, row-major, unrotated
  size_t vertices = 0;
  int coeffs = 0;               ///< K
  std::string transfer_file, light_file;
};

/// Load DIR/light.npy and DIR/transfer_<mode>.npy and check them against each other and
/// against expected_vertices (the scene mesh).
PrtArrays load_prt_arrays(const std::string& dir, const std::string& mode,
                          size_t expected_vertices);

/// Check an in-memory pair (tests build analytic ones): shapes, squares, finiteness.
void validate_prt_arrays(const PrtArrays& a, size_t expected_vertices);

/// The light rotated by R (the environment turned by R, sh/sh_rotation.h's convention), all
/// bands, as float32 [K, 3] for the GPU. R = identity returns the light unchanged.
std::vector<float> rotated_light_f32(const PrtArrays& a, const glm::dmat3& R);

}  // namespace prt
