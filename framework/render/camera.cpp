#include "render/camera.h"

#include <algorithm>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

namespace prt {

CameraClip camera_clip_for(const Camera& cam, double scene_radius) {
  double dist = glm::length(cam.eye - cam.target);
  double far_plane = std::max(100.0 * std::max(scene_radius, 1e-3), 4.0 * dist);
  return {static_cast<float>(far_plane * 1e-4), static_cast<float>(far_plane)};
}

glm::mat4 camera_view(const Camera& cam) {
  return glm::mat4(glm::lookAtRH(cam.eye, cam.target, cam.up));
}

glm::mat4 camera_projection(const Camera& cam, int width, int height, const CameraClip& clip) {
  glm::mat4 p = glm::perspectiveRH_ZO(static_cast<float>(glm::radians(cam.fov_deg)),
                                      static_cast<float>(width) / static_cast<float>(height),
                                      clip.near_plane, clip.far_plane);
  p[1][1] = -p[1][1];  // Vulkan: y down
  return p;
}

glm::mat4 camera_ray_from_ndc(const Camera& cam, int width, int height) {
  glm::mat4 rot = glm::mat4(glm::mat3(camera_view(cam)));
  return glm::inverse(camera_projection(cam, width, height, CameraClip{}) * rot);
}

}  // namespace prt
