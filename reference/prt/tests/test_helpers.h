// Helpers shared by the reference solution's tests: small envmaps, meshes, solver runs, and
// the closed forms the tests compare against.
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "envmap/envmap.h"
#include "mesh/mesh.h"
#include "sampling/sample_set.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"
#include "transfer/lesson_table.h"
#include "transfer/transfer_solver.h"
#include "visibility/visibility.h"

namespace prt {
/// The reference lesson this test binary links (parts_lesson(), built once).
inline const Lesson& lesson() {
  static const Lesson l = parts_lesson();
  return l;
}
}  // namespace prt

namespace prt::test {

/// A cube map of constant radiance c.
inline EnvMap constant_cubemap(glm::dvec3 c, int res) {
  std::array<std::vector<float>, 6> faces;
  for (auto& f : faces) {
    f.resize(static_cast<size_t>(res) * res * 3);
    for (size_t i = 0; i < f.size(); i += 3)
      f[i] = float(c.x), f[i + 1] = float(c.y), f[i + 2] = float(c.z);
  }
  return EnvMap::cubemap(res, std::move(faces), "test:constant");
}

/// The closed form of unshadowed transfer [Ramamoorthi & Hanrahan 2001, eq. 7–9; Sloan08
/// zonal rotation]: T_lm(n) = (ρ/π) · A_l · Y_lm(n), with A_l the clamped-cosine factors.
inline std::vector<double> unshadowed_closed_form(int order, glm::dvec3 n, double albedo) {
  std::vector<double> zonal(static_cast<size_t>(order + 1));
  for (int l = 0; l <= order; ++l) zonal[static_cast<size_t>(l)] = clamped_cosine_zonal(l);
  std::vector<double> t(static_cast<size_t>(sh_count(order)));
  zonal_rotate(zonal.data(), order, glm::normalize(n), t.data());
  for (double& x : t) x *= albedo / std::numbers::pi;
  return t;
}

/// The lesson's shadowed transfer at one mesh vertex, with its rays traced as the driver
/// traces them (from Visibility::vertex_origin, only samples above the horizon).
inline std::vector<double> shadowed_at(const Mesh& mesh, size_t v, double albedo,
                                       const SampleSet& samples, const Visibility& vis) {
  TransferVertex tv;
  tv.index = v;
  tv.position = glm::dvec3(mesh.positions[v]);
  tv.normal = glm::normalize(glm::dvec3(mesh.normals[v]));
  tv.albedo = albedo;
  std::vector<VisRay> rays;
  std::vector<size_t> which;
  for (size_t i = 0; i < samples.count(); ++i)
    if (glm::dot(tv.normal, samples.dirs[i]) > 0) {
      rays.push_back({vis.vertex_origin(v), samples.dirs[i], 1e30});
      which.push_back(i);
    }
  std::vector<uint8_t> ray_occ(rays.size()), occluded(samples.count(), 0);
  vis.occluded_stream(rays.data(), rays.size(), ray_occ.data());
  for (size_t r = 0; r < rays.size(); ++r) occluded[which[r]] = ray_occ[r];
  std::vector<double> t(static_cast<size_t>(samples.coeffs), 0.0);
  lesson().transfer_shadowed(tv, samples, VertexVisibility{occluded.data(), nullptr}, t.data());
  return t;
}

/// Translate a mesh in place.
inline void translate(Mesh& m, glm::dvec3 d) {
  for (auto& p : m.positions) p = glm::vec3(glm::dvec3(p) + d);
}

}  // namespace prt::test
