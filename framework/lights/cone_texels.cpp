// prtlab/lights/cone_texels.cpp — see cone_texels.h.
#include "lights/cone_texels.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>

#include "core/error.h"

namespace prt {

double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

ConeTexels::ConeTexels(const EnvMap& env, const glm::dvec3& axis, double max_angle)
    : max_angle_(max_angle) {
  PRT_ASSERT(max_angle > 0, "ConeTexels: max_angle > 0");
  PRT_ASSERT(std::abs(glm::length(axis) - 1) < 1e-9, "ConeTexels: unit axis");
  // A cheap dot-product pre-test with a little slack, then the stable angle.
  const double c = std::cos(std::min(max_angle * 1.001 + 1e-9, 3.14159265358979323846));
  std::vector<size_t> idx;
  std::vector<double> ang;
  std::vector<EnvTexel> tex;
  for (size_t i = 0, n = env.texel_count(); i < n; ++i) {
    const EnvTexel t = env.texel(i);
    if (glm::dot(t.dir, axis) < c) continue;
    const double a = angle_between(t.dir, axis);
    if (a > max_angle) continue;
    idx.push_back(i);
    ang.push_back(a);
    tex.push_back(t);
  }
  std::vector<size_t> order(idx.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ang[a] < ang[b]; });
  index_.reserve(order.size());
  texel_.reserve(order.size());
  angle_.reserve(order.size());
  w_.assign(order.size() + 1, 0.0);
  lw_.assign(order.size() + 1, glm::dvec3(0.0));
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t j = order[k];
    index_.push_back(idx[j]);
    texel_.push_back(tex[j]);
    angle_.push_back(ang[j]);
    w_[k + 1] = w_[k] + tex[j].solid_angle;
    lw_[k + 1] = lw_[k] + tex[j].radiance * tex[j].solid_angle;
  }
}

size_t ConeTexels::count_within(double theta) const {
  return static_cast<size_t>(std::upper_bound(angle_.begin(), angle_.end(), theta) -
                             angle_.begin());
}

bool ConeTexels::fill(double theta, glm::dvec3* fill) const {
  if (!(theta > 0) || kFillRingOuter * theta > max_angle_) return false;
  const size_t a = count_within(theta), b = count_within(kFillRingOuter * theta);
  const double w = w_[b] - w_[a];
  if (!(w > 0)) return false;
  *fill = (lw_[b] - lw_[a]) / w;
  return true;
}

}  // namespace prt
