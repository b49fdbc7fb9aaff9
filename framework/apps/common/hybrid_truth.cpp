// prtlab/apps/common/hybrid_truth.cpp — see hybrid_truth.h.
#include "apps/common/hybrid_truth.h"

#include <numbers>

#include <glm/geometric.hpp>

#include "core/parallel.h"
#include "envmap/envmap_convert.h"
#include "lights/light_extraction.h"

namespace prt {

std::vector<glm::dvec3> changed_texels_pixels(const std::vector<PixelSurface>& px,
                                              const EnvMap& env, const EnvMap& residual,
                                              const Visibility& vis) {
  std::vector<EnvTexel> delta;
  for (size_t i = 0; i < env.texel_count(); ++i) {
    EnvTexel a = env.texel(i);
    const EnvTexel b = residual.texel(i);
    if (a.radiance == b.radiance) continue;
    a.radiance -= b.radiance;
    delta.push_back(a);
  }
  std::vector<glm::dvec3> out(px.size(), glm::dvec3(0.0));
  parallel_for(px.size(), 16, [&](size_t b, size_t e, int) {
    std::vector<VisRay> rays;
    std::vector<const EnvTexel*> lit;
    std::vector<uint8_t> occ;
    for (size_t i = b; i < e; ++i) {
      if (!px[i].hit) continue;
      const glm::dvec3 o = vis.offset_origin(px[i].position, px[i].normal);
      rays.clear(), lit.clear();
      for (const EnvTexel& t : delta)
        if (glm::dot(t.dir, px[i].normal) > 0) rays.push_back({o, t.dir, 1e30}), lit.push_back(&t);
      occ.assign(rays.size(), 0);
      vis.occluded_stream(rays.data(), rays.size(), occ.data());
      glm::dvec3 s(0.0);
      for (size_t r = 0; r < rays.size(); ++r)
        if (!occ[r])
          s += lit[r]->radiance * lit[r]->solid_angle * glm::dot(lit[r]->dir, px[i].normal);
      out[i] = s * (px[i].albedo / std::numbers::pi);
    }
  });
  return out;
}

std::vector<glm::dvec3> hybrid_truth_pixels(const Lesson& lesson,
                                            const std::vector<PixelSurface>& px, const EnvMap& env,
                                            const Visibility& vis) {
  LightExtractionOptions all;
  all.count = kMaxLights;
  const LightExtraction split = extract_lights(lesson, env, all);
  std::vector<glm::dvec3> truth =
      brute_force_pixels(px, resample_to_cubemap(split.residual, 32, 4), vis);
  const auto suns = changed_texels_pixels(px, env, split.residual, vis);
  for (size_t i = 0; i < truth.size(); ++i) truth[i] += suns[i];
  return truth;
}

}  // namespace prt
