// prtlab/glossy/glossy_arrays.h — what `prtlab render` / `view` bind for glossy materials,
// read from the precompute directory (docs/cli.md) and checked against the scene.
//
//   DIR/glossy_vertices.npy         [Vg] uint32, ascending scene-mesh vertex of each row
//   DIR/transfer_glossy_<mode>.npy  [Vg, K, K] float32 or float16 (mode: unshadowed, or
//                                   shadowed for shadowed and interreflected — glossy_stage.h)
// become, for the GPU (no Vulkan types here):
//   matrices       the [Vg, K, K] array as float (a float16 file widened, exactly)
//   half_matrices  float16 files only: the same array as binary16 bits, as stored, plus one
//                  0 half at the end when Vg·K² is odd, so that the shader can read it as
//                  uint pairs (unpackHalf2x16; element i is half i & 1 of word i >> 1 — no
//                  per-vertex padding is needed, and the file's memory check stays exact)
//   row_of_vertex  [V] int32: g for a glossy vertex, −1 for a diffuse one (the shader's switch)
//   factors        [Vg, N+1] float: Ĝ_l of the row's material (phong_lobe.h), N = the data's order
// A scene without glossy materials gives an empty result and reads no file. Every mismatch is an
// InputError naming the file and "shape" (or the vertex) and saying to re-run precompute.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.h"
#include "scene/scene.h"

namespace prt {

struct GlossyRenderArrays {
  int coeffs = 0;                                    ///< K
  int bands = 0;                                     ///< N + 1 factors per row
  GlossyPrecision precision = GlossyPrecision::F32;  ///< the file's dtype (<f4 or <f2)
  std::vector<float> matrices;
  std::vector<uint16_t> half_matrices;  ///< F16 only: even length, see above
  std::vector<int32_t> row_of_vertex;
  std::vector<float> factors;
  std::string source;  ///< the matrix file, for messages
  bool empty() const { return matrices.empty(); }
};

/// The glossy file name precompute writes for a render mode ("interreflected" → shadowed):
/// "transfer_glossy_shadowed.npy"; glossy_transfer_file is DIR/ that.
std::string glossy_transfer_name(const std::string& mode);
std::string glossy_transfer_file(const std::string& dir, const std::string& mode);

/// mesh: build_scene_mesh(scene); coeffs: K of the diffuse arrays (must match).
GlossyRenderArrays load_glossy_render_arrays(const std::string& dir, const std::string& mode,
                                             const Scene& scene, const Mesh& mesh, int coeffs);

}  // namespace prt
