// prtlab/render/shadow_frame.h — a light's shadow-map frame (render/shadow_pass.h): the
// orthographic projection along ω_j fitted to the mesh's bounding box, and the light cone's
// tan θ that sizes the PCF kernel. Geometry only: no Vulkan.
//
// The fit: the box's 8 corners in a basis (t, b, ω_j), a square of side s = the larger extent
// + 2% each side (the normal offset and the kernels stay inside the map), depth 0 at the side
// nearest the light and 1 at the farthest, with 1% of the depth extent spare at each end.
#pragma once

#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace prt::vk {

inline constexpr uint32_t kShadowMapSize = 1024;  ///< texels per side of every map

/// tan θ of the cap of solid angle Ω: θ = acos(1 − Ω/2π); 0 for Ω ≤ 0 (a delta light).
double light_tan_half_angle(double solid_angle);

/// A light's orthographic shadow frame (above).
struct ShadowFrame {
  glm::mat4 clip_from_world{1.0f};  ///< world → (x, y ∈ [−1, 1], depth ∈ [0, 1], 1)
  float side = 1;                   ///< world size of the square map
  float depth_range = 1;            ///< world distance depth 0 → 1
  float texel = 1;                  ///< side / size
};
ShadowFrame fit_shadow_frame(const glm::dvec3& direction, const glm::dvec3& lo,
                             const glm::dvec3& hi, uint32_t size = kShadowMapSize);

}  // namespace prt::vk
