// prtlab/lights/cone_texels.h — the texels around a direction, nearest first, with running sums:
// the framework's helper for Part 7 (light extraction, transfer/lesson.h), part of the lesson API.
//
// A light is grown as a cone about its peak: cone(θ) = { t : angle(ω_t, axis) ≤ θ }, and the sky
// it sits on is the ring just outside, ring(θ) = { t : θ < angle(ω_t, axis) ≤ kFillRingOuter·θ }.
// ConeTexels sorts the texels within max_angle of the axis by that angle once (O(n log n)), so a
// cone is a prefix, cone(θ) = the first count_within(θ) entries, and the ring's mean radiance
//     fill(θ) = Σ_ring L ΔΩ / Σ_ring ΔΩ      (per RGB channel, solid-angle weighted)
// is two prefix-sum lookups, O(log n). What the light is — its excess over the fill, power,
// direction, size — and what the residual keeps is the lesson's
// (reference/prt/light_extraction.cpp).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "envmap/envmap.h"

namespace prt {

inline constexpr double kFillRingOuter = 1.5;  ///< the fill ring's outer angle, × the cone's radius

/// Angle between unit vectors a and b in radians, stable at 0 and π (acos of the dot product
/// loses half its digits near 0: 1e-8 rad comes out as 0 or 1.5e-8).
double angle_between(const glm::dvec3& a, const glm::dvec3& b);

/// Rec. 709 luminance of linear RGB: the weight light extraction ranks texels and lights by.
inline double rgb_luminance(const glm::dvec3& rgb) {
  return 0.2126 * rgb.x + 0.7152 * rgb.y + 0.0722 * rgb.z;
}

class ConeTexels {
 public:
  /// The texels of env within max_angle (rad, > 0) of the unit axis, sorted by that angle.
  ConeTexels(const EnvMap& env, const glm::dvec3& axis, double max_angle);

  size_t size() const { return index_.size(); }
  /// The k-th nearest texel (k < size()): direction, ΔΩ and env's radiance there.
  const EnvTexel& texel(size_t k) const { return texel_[k]; }
  /// Its index in env (EnvMap::texel(index(k)); residual[3·index(k) + c] in Part 7).
  size_t index(size_t k) const { return index_[k]; }
  /// Its angle to the axis (rad), non-decreasing in k.
  double angle(size_t k) const { return angle_[k]; }
  /// How many texels lie within angle θ of the axis: cone(θ) = entries [0, count_within(θ)).
  size_t count_within(double theta) const;
  /// The fill of cone(θ): the solid-angle-weighted mean radiance of ring(θ), per channel. false
  /// (and *fill untouched) when the ring holds no texel or reaches past max_angle (not all of it
  /// was collected).
  bool fill(double theta, glm::dvec3* fill) const;

 private:
  double max_angle_;
  std::vector<size_t> index_;
  std::vector<EnvTexel> texel_;
  std::vector<double> angle_;
  std::vector<double> w_;       // w_[k] = Σ_{j<k} ΔΩ_j
  std::vector<glm::dvec3> lw_;  // lw_[k] = Σ_{j<k} L_j ΔΩ_j
};

}  // namespace prt
