#include "apps/viewer/orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace prt::viewer {

OrbitCamera OrbitCamera::through(const Camera& scene_camera) {
  const glm::dvec3 offset = scene_camera.eye - scene_camera.target;
  const double d = glm::length(offset);
  OrbitCamera o;
  o.distance = static_cast<float>(d);
  o.yaw = static_cast<float>(std::atan2(offset.x, offset.z));
  o.pitch = static_cast<float>(std::asin(offset.y / std::max(1e-9, d)));
  return o;
}

void OrbitCamera::orbit(float dx, float dy) {
  yaw -= 0.01f * dx;
  pitch = std::clamp(pitch + 0.01f * dy, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::zoom(double steps) { distance *= static_cast<float>(std::pow(0.9, steps)); }

Camera OrbitCamera::camera(const Camera& scene_camera) const {
  Camera cam = scene_camera;
  cam.eye =
      cam.target + double(distance) * glm::dvec3(std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                                                 std::cos(yaw) * std::cos(pitch));
  cam.up = {0, 1, 0};
  return cam;
}

}  // namespace prt::viewer
