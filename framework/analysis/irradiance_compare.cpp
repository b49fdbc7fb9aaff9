// prtlab/analysis/irradiance_compare.cpp — brute-force cosine convolution and SH irradiance.
#include "analysis/irradiance_compare.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "analysis/error_metrics.h"
#include "core/error.h"
#include "core/parallel.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"

namespace prt {

std::vector<glm::dvec3> exact_irradiance(const EnvMap& env,
                                         const std::vector<glm::dvec3>& normals) {
  // Texels once into flat arrays (EnvTexel is computed per call).
  const size_t nt = env.texel_count();
  std::vector<glm::dvec3> dir(nt), lw(nt);
  for (size_t i = 0; i < nt; ++i) {
    const EnvTexel t = env.texel(i);
    dir[i] = t.dir;
    lw[i] = t.radiance * t.solid_angle;
  }
  std::vector<glm::dvec3> E(normals.size(), glm::dvec3(0.0));
  parallel_for(normals.size(), 4, [&](size_t b, size_t e, int) {
    for (size_t j = b; j < e; ++j) {
      glm::dvec3 s(0.0);
      for (size_t i = 0; i < nt; ++i) {
        const double c = glm::dot(normals[j], dir[i]);
        if (c > 0) s += c * lw[i];
      }
      E[j] = s;
    }
  });
  return E;
}

std::vector<glm::dvec3> sh_irradiance(const std::vector<double>& light, int light_order, int order,
                                      const std::vector<glm::dvec3>& normals) {
  PRT_ASSERT(order <= light_order, "sh_irradiance: order <= light order");
  const size_t nc = static_cast<size_t>(sh_count(order));
  std::vector<double> Ek(nc * 3);
  irradiance_coeffs(light.data(), order, Ek.data(), 3);
  std::vector<glm::dvec3> out(normals.size());
  std::vector<double> y(nc);
  for (size_t j = 0; j < normals.size(); ++j) {
    eval_sh(order, normals[j], y.data());
    glm::dvec3 s(0.0);
    for (size_t k = 0; k < nc; ++k) s += y[k] * glm::dvec3(Ek[k * 3], Ek[k * 3 + 1], Ek[k * 3 + 2]);
    out[j] = s;
  }
  return out;
}

std::vector<IrradianceError> irradiance_errors(const std::vector<double>& light, int light_order,
                                               const std::vector<glm::dvec3>& exact,
                                               const std::vector<glm::dvec3>& normals,
                                               int max_order) {
  PRT_ASSERT(exact.size() == normals.size(), "irradiance_errors: one exact value per normal");
  std::vector<double> ref(exact.size());
  double mean = 0;
  for (size_t j = 0; j < exact.size(); ++j) mean += (ref[j] = luminance(exact[j]));
  mean /= std::max<size_t>(1, exact.size());
  std::vector<IrradianceError> out;
  for (int N = 0; N <= max_order; ++N) {
    const auto EN = sh_irradiance(light, light_order, N, normals);
    std::vector<double> t(EN.size());
    IrradianceError e;
    e.order = N;
    e.min_irradiance = 1e300;
    for (size_t j = 0; j < EN.size(); ++j) {
      t[j] = luminance(EN[j]);
      e.min_irradiance = std::min(e.min_irradiance, t[j]);
    }
    e.rel_rms = relative_rms_error(t, ref);
    e.max_rel = mean > 0 ? max_abs_difference(t.data(), ref.data(), t.size()) / mean : 0.0;
    out.push_back(e);
  }
  return out;
}

}  // namespace prt
