#include "transfer/brute_force.h"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/parallel.h"

namespace prt {

std::vector<glm::dvec3> brute_force_radiance(const std::vector<ShadingPoint>& points,
                                             const EnvMap& env, const Visibility* vis) {
  const size_t nt = env.texel_count();
  std::vector<EnvTexel> texels(nt);
  for (size_t i = 0; i < nt; ++i) texels[i] = env.texel(i);
  std::vector<glm::dvec3> out(points.size(), glm::dvec3(0.0));
  parallel_for(points.size(), 1, [&](size_t b, size_t e, int) {
    std::vector<VisRay> rays;
    std::vector<size_t> which;
    std::vector<uint8_t> occluded;
    for (size_t j = b; j < e; ++j) {
      const glm::dvec3& n = points[j].normal;
      rays.clear();
      which.clear();
      for (size_t t = 0; t < nt; ++t) {
        if (glm::dot(n, texels[t].dir) <= 0.0) continue;
        which.push_back(t);
        if (vis) rays.push_back({points[j].origin, texels[t].dir, 1e30});
      }
      occluded.assign(which.size(), 0);
      if (vis) vis->occluded_stream(rays.data(), rays.size(), occluded.data());
      glm::dvec3 sum(0.0);
      for (size_t r = 0; r < which.size(); ++r) {
        if (occluded[r]) continue;
        const EnvTexel& t = texels[which[r]];
        sum += t.radiance * (glm::dot(n, t.dir) * t.solid_angle);
      }
      out[j] = (points[j].albedo / std::numbers::pi) * sum;
    }
  });
  return out;
}

std::vector<glm::dvec3> brute_force_radiance(const Mesh& mesh, const std::vector<double>& albedo,
                                             const EnvMap& env, const Visibility* vis,
                                             const std::vector<size_t>& vertices) {
  std::vector<ShadingPoint> points(vertices.size());
  for (size_t j = 0; j < vertices.size(); ++j) {
    const size_t v = vertices[j];
    PRT_ASSERT(v < mesh.vertex_count(), "vertex index in range");
    if (vis) points[j].origin = vis->vertex_origin(v);
    points[j].normal = glm::normalize(glm::dvec3(mesh.normals[v]));
    points[j].albedo = albedo[v];
  }
  return brute_force_radiance(points, env, vis);
}

std::vector<glm::dvec3> prt_radiance(const std::vector<double>& transfer, int coeffs,
                                     const std::vector<double>& light) {
  const size_t nc = static_cast<size_t>(coeffs);
  PRT_ASSERT(light.size() == 3 * nc && transfer.size() % nc == 0, "shapes agree");
  std::vector<glm::dvec3> out(transfer.size() / nc, glm::dvec3(0.0));
  for (size_t v = 0; v < out.size(); ++v)
    for (size_t k = 0; k < nc; ++k)
      out[v] += transfer[v * nc + k] * glm::dvec3(light[3 * k], light[3 * k + 1], light[3 * k + 2]);
  return out;
}

}  // namespace prt
