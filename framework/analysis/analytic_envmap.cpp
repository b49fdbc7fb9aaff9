// prtlab/analysis/analytic_envmap.cpp — closed-form SH of the sweep's test lights.
#include "analysis/analytic_envmap.h"

#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"

namespace prt {

double scaled_spherical_bessel_i(int l, double x) {
  if (!(x >= 0 && x <= 200) || l < 0)
    throw InputError("", "kappa",
                     "scaled_spherical_bessel_i needs 0 <= x <= 200 and l >= 0, got x = " +
                         std::to_string(x) + ", l = " + std::to_string(l));
  // i_l(x) = x^l/(2l+1)!! · Σ_k (x²/2)^k / (k! Π_{j=1..k}(2l+2j+1))   [Abramowitz64, 10.2.5]
  // Multiply by e^{−x} inside the log of the prefactor so nothing overflows for x ≤ 200.
  double log_pref = -x;
  for (int j = 1; j <= l; ++j) log_pref += std::log(x) - std::log(2.0 * j + 1.0);
  if (x == 0) return l == 0 ? 1.0 : 0.0;
  double term = 1.0, sum = 1.0;
  const double h = 0.5 * x * x;
  for (int k = 1; k < 2000; ++k) {
    term *= h / (k * (2.0 * l + 2.0 * k + 1.0));
    sum += term;
    if (term < 1e-17 * sum) break;
  }
  return std::exp(log_pref + std::log(sum));
}

RadianceFn BandLimitedLight::radiance() const {
  const BandLimitedLight self = *this;
  return [self](const glm::dvec3& w) {
    double y[9];
    eval_sh(2, w, y);
    double v = self.c0;
    for (int k = 1; k < 9; ++k) v += self.a[k] * y[k];
    return glm::dvec3(v);
  };
}

std::vector<double> BandLimitedLight::coeffs(int order) const {
  std::vector<double> c(static_cast<size_t>(sh_count(order)), 0.0);
  c[0] = c0 * std::sqrt(4.0 * std::numbers::pi);
  for (int k = 1; k < 9 && k < sh_count(order); ++k) c[static_cast<size_t>(k)] = a[k];
  return c;
}

RadianceFn VmfLight::radiance() const {
  const double k = kappa, a = amp, b = base;
  const glm::dvec3 d = glm::normalize(axis);
  return [k, a, b, d](const glm::dvec3& w) {
    return glm::dvec3(b + a * std::exp(k * (glm::dot(w, d) - 1.0)));
  };
}

std::vector<double> VmfLight::coeffs(int order) const {
  std::vector<double> zonal(static_cast<size_t>(order + 1));
  for (int l = 0; l <= order; ++l)
    zonal[static_cast<size_t>(l)] = 2.0 * std::numbers::pi *
                                    std::sqrt((2.0 * l + 1.0) / (4.0 * std::numbers::pi)) * amp *
                                    2.0 * scaled_spherical_bessel_i(l, kappa);
  zonal[0] += base * std::sqrt(4.0 * std::numbers::pi);
  std::vector<double> c(static_cast<size_t>(sh_count(order)));
  zonal_rotate(zonal.data(), order, glm::normalize(axis), c.data());
  return c;
}

}  // namespace prt
