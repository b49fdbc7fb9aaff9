#include "render/prt_arrays.h"

#include <cmath>

#include "core/error.h"
#include "core/limits.h"
#include "core/npy.h"
#include "glossy/glossy_materials.h"
#include "glossy/glossy_precompute.h"
#include "precompute/precompute.h"
#include "sh/sh.h"
#include "sh/sh_rotation.h"

namespace prt {
namespace {

// Finite and within kMaxArrayMagnitude (core/limits.h): the shader's K-term dot products of
// light × transfer stay far from float overflow.
template <typename T>
void check_finite(const std::vector<T>& v, size_t row, const std::string& file) {
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string at =
        "value [" + std::to_string(i / row) + ", " + std::to_string(i % row) + "]";
    if (!std::isfinite(v[i]))
      throw InputError(file, "data", at + " is " + (std::isnan(v[i]) ? "NaN" : "Inf"));
    if (std::fabs(double(v[i])) > kMaxArrayMagnitude)
      throw InputError(file, "data",
                       at + " is " + format_limit(double(v[i])) + ", beyond " +
                           format_limit(kMaxArrayMagnitude) + " in magnitude (core/limits.h)");
  }
}

}  // namespace

void validate_prt_arrays(const PrtArrays& a, size_t expected_vertices) {
  const std::string rerun = "; re-run `prtlab precompute` for this scene";
  if (a.coeffs <= 0 || sh_order_of(static_cast<size_t>(a.coeffs)) < 0)
    throw InputError(a.light_file, "shape",
                     "K = " + std::to_string(a.coeffs) + " is not a square (N+1)^2" + rerun);
  if (a.light.size() != static_cast<size_t>(a.coeffs) * 3)
    throw InputError(a.light_file, "shape",
                     "expected [K, 3] with K = " + std::to_string(a.coeffs) + rerun);
  if (a.transfer.size() != a.vertices * static_cast<size_t>(a.coeffs))
    throw InputError(a.transfer_file, "shape",
                     "expected [V, " + std::to_string(a.coeffs) + "] (K of light.npy), got " +
                         std::to_string(a.transfer.size()) +
                         " values for V = " + std::to_string(a.vertices) + rerun);
  if (a.vertices != expected_vertices)
    throw InputError(a.transfer_file, "shape",
                     "has " + std::to_string(a.vertices) + " vertices but the scene mesh has " +
                         std::to_string(expected_vertices) +
                         " (precomputed for another mesh or scene?)" + rerun);
  check_finite(a.light, 3, a.light_file);
  check_finite(a.transfer, static_cast<size_t>(a.coeffs), a.transfer_file);
}

namespace {

PrtArrays prt_arrays_of(const Generation& g, const std::string& mode, size_t expected_vertices) {
  PrtArrays a;
  a.light_file = g.path("light.npy");
  a.transfer_file = g.path("transfer_" + mode + ".npy");
  NpyArray light = read_npy_checked(a.light_file, {-1, 3});
  NpyArray transfer = read_npy_checked(a.transfer_file, {-1, -1});
  a.coeffs = static_cast<int>(light.shape[0]);
  if (transfer.shape[1] != light.shape[0])
    throw InputError(a.transfer_file, "shape",
                     "has K = " + std::to_string(transfer.shape[1]) + " coefficients but " +
                         a.light_file + " has K = " + std::to_string(light.shape[0]) +
                         " (both must come from the same precompute run)");
  a.vertices = transfer.shape[0];
  a.light = light.to_f64();
  a.transfer = transfer.to_f32();
  validate_prt_arrays(a, expected_vertices);
  return a;
}

HybridArrays hybrid_arrays_of(const Generation& g, int coeffs) {
  HybridArrays h;
  h.source = g.path("lights.npy");
  const std::string res_file = g.path("light_residual.npy");
  const NpyArray rows = read_npy_checked(h.source, {-1, kLightColumns});
  const NpyArray res = read_npy_checked(res_file, {-1, 3});
  const std::vector<double> r = rows.to_f64();
  check_finite(r, kLightColumns, h.source);
  h.lights = lights_from_array(r, h.source);
  h.residual = res.to_f64();
  check_finite(h.residual, 3, res_file);
  if (static_cast<int>(res.shape[0]) != coeffs)
    throw InputError(res_file, "shape",
                     "has K = " + std::to_string(res.shape[0]) + " but light.npy has K = " +
                         std::to_string(coeffs) + " (both must come from the same precompute run)");
  return h;
}

/// The hybrid's arrays of g, or the empty result with meta.json's note when g lists none.
HybridArrays hybrid_arrays_in(const Generation& g, int coeffs) {
  if (!g.lists("lights.npy")) {
    HybridArrays h;
    h.note = "no lights extracted";
    if (g.meta.contains("stages"))
      for (const auto& st : g.meta["stages"])
        if (st.value("name", "") == "lights" && st.contains("reason"))
          h.note = st.value("status", "skipped") + ": " + st.value("reason", h.note);
    return h;
  }
  g.verify("lights.npy");
  g.verify("light_residual.npy");
  return hybrid_arrays_of(g, coeffs);
}

}  // namespace

PrtArrays load_prt_arrays(const std::string& dir, const std::string& mode, size_t expected_vertices,
                          const SceneKeys& keys) {
  return read_one_generation(
      dir, {"light.npy", "transfer_" + mode + ".npy"}, keys,
      [&](const Generation& g) { return prt_arrays_of(g, mode, expected_vertices); });
}

HybridArrays load_hybrid_arrays(const std::string& dir, int coeffs, const SceneKeys& keys) {
  return read_one_generation(dir, {}, keys,
                             [&](const Generation& g) { return hybrid_arrays_in(g, coeffs); });
}

RenderArrays load_render_arrays(const std::string& dir, const std::string& mode, const Scene& scene,
                                const Mesh& mesh, const SceneKeys& keys, bool hybrid,
                                const std::function<void()>& after_diffuse) {
  std::vector<std::string> need = {"light.npy", "transfer_" + mode + ".npy"};
  if (!glossy_vertices(mesh, glossy_material_mask(scene)).empty())
    need.insert(need.end(), {"glossy_vertices.npy", glossy_transfer_name(mode)});
  return read_one_generation(dir, need, keys, [&](const Generation& g) {
    RenderArrays r;
    r.prt = prt_arrays_of(g, mode, mesh.vertex_count());
    if (after_diffuse) after_diffuse();
    r.glossy = load_glossy_render_arrays(g.dir, mode, scene, mesh, r.prt.coeffs);
    if (hybrid) r.hybrid = hybrid_arrays_in(g, r.prt.coeffs);
    return r;
  });
}

std::vector<float> rotated_light_f32(const PrtArrays& a, const glm::dmat3& R,
                                     const LightRotation& rotate) {
  std::vector<double> l = a.light;
  if (R != glm::dmat3(1.0)) {
    const int order = sh_order_of(static_cast<size_t>(a.coeffs));
    PRT_ASSERT(order >= 0, "validated light");
    if (rotate)
      rotate(R, order, a.light.data(), l.data());
    else
      ShRotation(R, order).apply_rgb(a.light.data(), l.data());
  }
  return std::vector<float>(l.begin(), l.end());
}

}  // namespace prt
