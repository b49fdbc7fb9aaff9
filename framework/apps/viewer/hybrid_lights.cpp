// prtlab/apps/viewer/hybrid_lights.cpp — see hybrid_lights.h.
#include "apps/viewer/hybrid_lights.h"

namespace prt::viewer {

HybridLights::HybridLights(const vk::Device& device, const vk::CommandPool& pool,
                           const ShaderLibrary& shaders, vk::MeshPass& mesh_pass,
                           const std::string& prt_dir, const Scene& scene, const Mesh& mesh,
                           const EnvMap& env, int coeffs)
    : shadow_(device, pool, shaders) {
  mesh_pass.attach_lights(shadow_.set_layout());
  reload(prt_dir, scene, mesh, env, coeffs, mesh_pass);
}

void HybridLights::reload(const std::string& prt_dir, const Scene& scene, const Mesh& mesh,
                          const EnvMap& env, int coeffs, vk::MeshPass& mesh_pass) {
  if (prt_dir.empty() || coeffs <= 0) {
    arrays_ = HybridArrays{};
    arrays_.note = "no --prt data";
    return;
  }
  HybridArrays a = load_hybrid_arrays(prt_dir, coeffs, scene_keys(scene, mesh, env));
  arrays_ = std::move(a);
  uploaded_.reset();  // prepare() uploads the new lights (and their count) at the next frame
  if (!available()) return;
  residual_.light = arrays_.residual;
  residual_.coeffs = coeffs;
  residual_.light_file = arrays_.source;
  if (!mesh_set_) {
    const std::vector<double> albedo = vertex_albedo(scene, mesh);
    const Bounds b = mesh.bounds();
    shadow_.set_mesh(b.lo, b.hi, std::vector<float>(albedo.begin(), albedo.end()), mesh_pass);
    mesh_set_ = true;
  }
}

std::vector<float> HybridLights::prepare(HybridMode mode, const glm::dmat3& R,
                                         const PrtArrays& full, const LightRotation& rotate,
                                         vk::MeshPass& mesh_pass) {
  if (!available() || mode == HybridMode::PrtOnly) return rotated_light_f32(full, R, rotate);
  if (!uploaded_ || *uploaded_ != R) {
    std::vector<vk::ShadowLight> sl;
    for (const ExtractedLight& l : rotate_lights(arrays_.lights, R))
      sl.push_back({l.direction, l.power, l.solid_angle});
    shadow_.set_lights(sl);
    mesh_pass.set_shadow_lights(static_cast<int>(sl.size()));
    uploaded_ = R;
  }
  return rotated_light_f32(residual_, R, rotate);
}

vk::MeshShading HybridLights::shading(HybridMode mode, vk::MeshShading prt) {
  return mode == HybridMode::Hybrid       ? vk::MeshShading::Hybrid
         : mode == HybridMode::LightsOnly ? vk::MeshShading::Lights
                                          : prt;
}

void HybridLights::record_shadows(VkCommandBuffer cmd, HybridMode mode,
                                  const vk::MeshPass& mesh_pass) {
  if (available() && mode != HybridMode::PrtOnly)
    shadow_.record(cmd, mesh_pass, static_cast<int>(arrays_.lights.size()));
}

}  // namespace prt::viewer
