// A plain lesson for the stability suite, written from lesson.h's equations (not copied from
// reference/, which a student release does not have). nan_vertex ≥ 0 makes the shadowed
// transfer of that vertex NaN, to check that the framework's stage checks name it.
#pragma once

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "sh/sh.h"
#include "transfer/lesson.h"

namespace prt::stability {

inline long nan_vertex = -1;  // test-only switch; every test resets it

inline void project(const EnvMap& env, int order, double* out) {
  const int nc = sh_count(order);
  std::vector<double> y(static_cast<size_t>(nc));
  for (size_t i = 0; i < env.texel_count(); ++i) {
    const EnvTexel t = env.texel(i);
    eval_sh(order, t.dir, y.data());
    for (int k = 0; k < nc; ++k)
      for (int c = 0; c < 3; ++c) out[k * 3 + c] += t.radiance[c] * y[k] * t.solid_angle;
  }
}

inline void accumulate(const TransferVertex& v, const SampleSet& s, const uint8_t* occluded, bool want_occluded,
                       double* out) {
  for (size_t i = 0; i < s.count(); ++i) {
    const double c = glm::dot(v.normal, s.dirs[i]);
    if (c <= 0) continue;
    if (occluded && (occluded[i] != 0) != want_occluded) continue;
    for (int k = 0; k < s.coeffs; ++k) out[k] += c * s.sh_of(i)[k];
  }
  for (int k = 0; k < s.coeffs; ++k) out[k] *= v.albedo / M_PI * s.weight;
}

inline void unshadowed(const TransferVertex& v, const SampleSet& s, double* out) { accumulate(v, s, nullptr, false, out); }

inline void shadowed(const TransferVertex& v, const SampleSet& s, const VertexVisibility& vis, double* out) {
  accumulate(v, s, vis.occluded, false, out);
  if (static_cast<long>(v.index) == nan_vertex) out[0] = std::nan("");
}

inline void bounce(const TransferVertex& v, const SampleSet& s, const VertexVisibility& vis,
                   const TransferField& prev, double* out) {
  std::vector<double> t(static_cast<size_t>(s.coeffs));
  for (size_t i = 0; i < s.count(); ++i) {
    const double c = glm::dot(v.normal, s.dirs[i]);
    if (c <= 0 || !vis.occluded[i]) continue;
    prev.interpolate(vis.hits[i], t.data());
    for (int k = 0; k < s.coeffs; ++k) out[k] += c * t[static_cast<size_t>(k)];
  }
  for (int k = 0; k < s.coeffs; ++k) out[k] *= v.albedo / M_PI * s.weight;
}

inline void rotate12(const glm::dmat3&, const double* in, double* out) {
  for (int k = 0; k < 9; ++k) out[k] = in[k];
}

inline const Lesson& test_lesson() {
  static const Lesson l{"stability-test", project, unshadowed, shadowed, bounce, rotate12, ""};
  return l;
}

}  // namespace prt::stability
