// prtlab/analysis/ringing.cpp — sky + sun coefficients, minima, Sloan's deringing width.
#include "analysis/ringing.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"

namespace prt {

std::vector<double> sun_sky_coeffs(int order, double sky, double sun_irradiance,
                                   const glm::dvec3& dir) {
  std::vector<double> c = eval_sh(order, glm::normalize(dir));
  for (double& v : c) v *= sun_irradiance;
  c[0] += sky * std::sqrt(4.0 * std::numbers::pi);
  return c;
}

double min_over_directions(const std::vector<double>& c, int order,
                           const std::vector<glm::dvec3>& dirs) {
  double m = 1e300;
  for (const auto& d : dirs) m = std::min(m, eval_sh_sum(order, c.data(), d));
  return m;
}

std::vector<double> to_irradiance(const std::vector<double>& c, int order) {
  std::vector<double> e(c.size());
  irradiance_coeffs(c.data(), order, e.data(), 1);
  return e;
}

std::vector<double> windowed(const std::vector<double>& c, int order, ShWindow kind, double param) {
  std::vector<double> w = c;
  apply_sh_window(w.data(), order, kind, param, 1);
  return w;
}

double dering_hann_width(const std::vector<double>& c, int order,
                         const std::vector<glm::dvec3>& dirs) {
  PRT_ASSERT(!c.empty() && c[0] >= 0, "dering_hann_width: band 0 must be non-negative");
  constexpr double kMaxWidth = 1e3;
  auto ok = [&](double h) {
    return min_over_directions(windowed(c, order, ShWindow::Hann, h), order, dirs) >= 0;
  };
  if (ok(kMaxWidth)) return kMaxWidth;
  double lo = 1.0, hi = kMaxWidth;  // ok(lo) holds: only band 0 survives a width of 1
  for (int it = 0; it < 40; ++it) {
    const double mid = std::sqrt(lo * hi);  // geometric bisection: the bracket spans 3 decades
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace prt
