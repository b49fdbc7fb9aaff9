// prtlab/render/shadow_frame.cpp — a light's shadow-map frame (shadow_frame.h).
#include "render/shadow_frame.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace prt::vk {

double light_tan_half_angle(double solid_angle) {
  if (!(solid_angle > 0)) return 0.0;
  const double c = std::clamp(1.0 - solid_angle / (2.0 * std::numbers::pi), -1.0, 1.0);
  return std::tan(std::acos(c));
}

ShadowFrame fit_shadow_frame(const glm::dvec3& direction, const glm::dvec3& lo,
                             const glm::dvec3& hi, uint32_t size) {
  const glm::dvec3 w = glm::normalize(direction);
  const glm::dvec3 a = std::abs(w.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 t = glm::normalize(glm::cross(a, w)), b = glm::cross(w, t);
  glm::dvec3 mn(1e300), mx(-1e300);  // the box in (t, b, w) coordinates
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 p(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
    const glm::dvec3 q(glm::dot(p, t), glm::dot(p, b), glm::dot(p, w));
    mn = glm::min(mn, q);
    mx = glm::max(mx, q);
  }
  const double side0 = std::max({mx.x - mn.x, mx.y - mn.y, 1e-6});
  const double side = side0 * 1.04;  // 2% each side: the normal offset and kernels stay inside
  const double cx = 0.5 * (mn.x + mx.x), cy = 0.5 * (mn.y + mx.y);
  const double pad = 0.01 * std::max(mx.z - mn.z, 1e-6);
  const double znear = mx.z + pad, range = (mx.z - mn.z) + 2 * pad;
  glm::dmat4 m(0.0);  // glm: m[column][row]
  for (int i = 0; i < 3; ++i) {
    m[i][0] = 2.0 * t[i] / side;
    m[i][1] = 2.0 * b[i] / side;
    m[i][2] = -w[i] / range;  // depth 0 nearest the light
  }
  m[3][0] = -2.0 * cx / side;
  m[3][1] = -2.0 * cy / side;
  m[3][2] = znear / range;
  m[3][3] = 1.0;
  ShadowFrame f;
  f.clip_from_world = glm::mat4(m);
  f.side = static_cast<float>(side);
  f.depth_range = static_cast<float>(range);
  f.texel = static_cast<float>(side / size);
  return f;
}

}  // namespace prt::vk
