// prtlab/apps/viewer/hybrid_lights.h — the viewer's hybrid (docs/hybrid.md): the lights of the
// --prt DIR as shadow maps, and the PRT only / hybrid / lights toggle (panel "shading", key L).
//
// Read from DIR/lights.npy and DIR/light_residual.npy (render/prt_arrays.h) at the first load of
// the --prt arrays and again by reload() whenever the viewer re-reads them (a new precompute run
// into DIR: other lights, none, or lights where there were none); a DIR without them (precompute
// said "skipped: no lights extracted") offers PRT only. The lights
// turn with the environment: directions R·ω_j for the panel's light rotation R, the residual's
// SH by the lesson's rotation like the full light. Per frame: light() is the SH the mesh pass
// binds (the residual's in hybrid mode), record_shadows() the depth passes before the
// swapchain's render pass, shading() the mesh-pass variant.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <glm/mat3x3.hpp>

#include "analysis/hybrid_reference.h"
#include "render/mesh_pass.h"
#include "render/prt_arrays.h"
#include "render/shadow_pass.h"
#include "scene/scene.h"

namespace prt::viewer {

class HybridLights {
 public:
  /// Reads DIR's lights (prt_dir "" or none in DIR: unavailable, note() says why); attaches the
  /// lights set to the mesh pass. InputError for arrays that do not fit the scene.
  HybridLights(const vk::Device& device, const vk::CommandPool& pool, const ShaderLibrary& shaders,
               vk::MeshPass& mesh_pass, const std::string& prt_dir, const Scene& scene,
               const Mesh& mesh, const EnvMap& env, int coeffs);

  /// Re-reads DIR's lights (after a new precompute run into it). All or nothing: an InputError
  /// leaves the previous lights in place.
  void reload(const std::string& prt_dir, const Scene& scene, const Mesh& mesh, const EnvMap& env,
              int coeffs, vk::MeshPass& mesh_pass);

  bool available() const { return !arrays_.residual.empty(); }
  const std::string& note() const { return arrays_.note; }
  size_t light_count() const { return arrays_.lights.size(); }

  /// For `mode` at rotation R (call after the previous frame's fence): uploads the rotated
  /// lights when they changed; returns the SH light to bind — the residual in hybrid mode, else
  /// `full` — already rotated.
  std::vector<float> prepare(HybridMode mode, const glm::dmat3& R, const PrtArrays& full,
                             const LightRotation& rotate, vk::MeshPass& mesh_pass);
  /// The variant for mode (PrtOnly: `prt`, the viewer's own choice).
  static vk::MeshShading shading(HybridMode mode, vk::MeshShading prt);
  /// The depth passes, outside the render pass, when the lights moved (nothing for PrtOnly).
  void record_shadows(VkCommandBuffer cmd, HybridMode mode, const vk::MeshPass& mesh_pass);
  /// The shadow pass's part of the mesh pass's draw, for all the lights (ShadowPass::draw_params:
  /// set 1, the shadow attributes, the triangles' split once the maps were kept for a frame).
  void draw_params(vk::MeshDrawParams& m) const {
    shadow_.draw_params(static_cast<int>(arrays_.lights.size()), m);
  }

 private:
  vk::ShadowPass shadow_;
  HybridArrays arrays_;
  PrtArrays residual_;
  std::optional<glm::dmat3> uploaded_;  ///< the rotation the uploaded lights were turned by
  bool mesh_set_ = false;               ///< shadow_.set_mesh ran (the first time lights appear)
};

}  // namespace prt::viewer
