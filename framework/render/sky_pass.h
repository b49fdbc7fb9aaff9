// prtlab/render/sky_pass.h — the background: the environment map as a cube texture, sampled
// along each pixel's view ray and turned with the light rotation.
//
// The cube's layers are the framework's cubemap faces as stored (envmap/cube_faces.h: Vulkan
// order +X, −X, +Y, −Y, +Z, −Z and the spec's (s, t)), uploaded byte for byte as RGBA32F.
// A lat-long map is resampled to a cube first (envmap/envmap_convert.h, face size W/4): the
// background is for looking at, the SH projection never reads this copy.
// Filtering is linear when the device can filter RGBA32F, nearest otherwise.
#pragma once

#include <array>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "envmap/envmap.h"
#include "render/shader_library.h"
#include "render/vk_pipeline.h"

namespace prt::vk {

struct SkyDrawParams {
  glm::mat4 ray_from_ndc{1.0f};    ///< inverse(projection · view-rotation)
  glm::mat3 env_from_world{1.0f};  ///< R⁻¹ for a light rotation R
  float scale = 1.0f;
};

class SkyPass {
 public:
  SkyPass(const Device& device, const CommandPool& pool, VkRenderPass render_pass,
          const ShaderLibrary& shaders);
  void set_envmap(const EnvMap& env);
  bool has_envmap() const { return static_cast<bool>(cube_.handle()); }
  void draw(VkCommandBuffer cmd, const SkyDrawParams& params) const;

 private:
  const Device& device_;
  const CommandPool& pool_;
  DescriptorSetLayout set_layout_;
  PipelineLayout layout_;
  DescriptorSet set_;
  Pipeline pipeline_;
  Sampler sampler_;
  Image cube_;
};

/// The six faces (Vulkan order), res×res×3 floats each, of any envmap: a cubemap's own
/// faces, or a lat-long map resampled by resample_to_cubemap.
std::array<std::vector<float>, 6> envmap_cube_faces(const EnvMap& env, int* res);

}  // namespace prt::vk
