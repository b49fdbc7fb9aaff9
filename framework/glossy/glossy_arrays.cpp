// prtlab/glossy/glossy_arrays.cpp — load and check the glossy arrays for the renderer.
#include "glossy/glossy_arrays.h"

#include <cmath>

#include "core/error.h"
#include "core/npy.h"
#include "glossy/glossy_materials.h"
#include "glossy/glossy_precompute.h"
#include "sh/sh.h"

namespace prt {

std::string glossy_transfer_name(const std::string& mode) {
  return std::string("transfer_glossy_") + (mode == "unshadowed" ? "unshadowed" : "shadowed") +
         ".npy";
}

std::string glossy_transfer_file(const std::string& dir, const std::string& mode) {
  return dir + "/" + glossy_transfer_name(mode);
}

GlossyRenderArrays load_glossy_render_arrays(const std::string& dir, const std::string& mode,
                                             const Scene& scene, const Mesh& mesh, int coeffs) {
  GlossyRenderArrays g;
  const std::vector<uint32_t> expected = glossy_vertices(mesh, glossy_material_mask(scene));
  if (expected.empty()) return g;
  const std::string rerun = "; re-run `prtlab precompute` for this scene";
  const std::string vfile = dir + "/glossy_vertices.npy";
  const std::vector<double> rows = read_npy_checked(vfile, {-1}).to_f64();
  if (rows.size() != expected.size())
    throw InputError(vfile, "shape",
                     std::to_string(rows.size()) + " glossy vertices, the scene has " +
                         std::to_string(expected.size()) + rerun);
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i] != double(expected[i]))
      throw InputError(vfile, "row " + std::to_string(i),
                       "vertex " + std::to_string(static_cast<long long>(rows[i])) +
                           ", the scene's glossy vertex there is " + std::to_string(expected[i]) +
                           rerun);
  g.source = glossy_transfer_file(dir, mode);
  const long K = coeffs;
  const NpyArray m = read_npy_checked(g.source, {static_cast<long>(expected.size()), K, K});
  g.matrices = m.to_f32();  // exact for <f2 (every half is a float)
  if (m.type == NpyType::F16) {
    g.precision = GlossyPrecision::F16;
    g.half_matrices = m.f16_bits();
    if (g.half_matrices.size() % 2) g.half_matrices.push_back(0);  // whole uint pairs
  }
  for (size_t i = 0; i < g.matrices.size(); ++i)
    if (!std::isfinite(g.matrices[i]))
      throw InputError(g.source, "entry " + std::to_string(i), "is NaN or Inf" + rerun);
  g.coeffs = coeffs;
  const int order = sh_order_of(static_cast<size_t>(coeffs));
  PRT_ASSERT(order >= 0, "coeffs is a square (the diffuse arrays were validated)");
  g.bands = order + 1;
  const std::vector<GlossyLobe> lobes = scene_lobes(scene, order);
  g.row_of_vertex.assign(mesh.vertex_count(), -1);
  g.factors.reserve(expected.size() * static_cast<size_t>(g.bands));
  for (size_t r = 0; r < expected.size(); ++r) {
    const uint32_t v = expected[r];
    g.row_of_vertex[v] = static_cast<int32_t>(r);
    const GlossyLobe& lobe = lobes[mesh.vertex_material[v]];
    for (int l = 0; l < g.bands; ++l) g.factors.push_back(static_cast<float>(lobe.factors[l]));
  }
  return g;
}

}  // namespace prt
