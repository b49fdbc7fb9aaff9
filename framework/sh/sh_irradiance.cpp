// prtlab/sh/sh_irradiance.cpp — clamped-cosine factors, irradiance and zonal rotation.
#include "sh/sh_irradiance.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "sh/sh.h"

namespace prt {

double clamped_cosine_factor(int l) {
  PRT_ASSERT(l >= 0, "clamped_cosine_factor: l >= 0");
  if (l == 0) return std::numbers::pi;
  if (l == 1) return 2.0 * std::numbers::pi / 3.0;
  if (l % 2 == 1) return 0.0;
  double central = 1.0;  // C(j, j/2) / 2^j for even j, from j = 0
  for (int j = 2; j <= l; j += 2) central *= double(j - 1) / j;
  const double sign = (l / 2 - 1) % 2 == 0 ? 1.0 : -1.0;
  return 2.0 * std::numbers::pi * sign / (double(l + 2) * (l - 1)) * central;  // [RH01a, eq. 9]
}

double clamped_cosine_zonal(int l) {
  return std::sqrt((2.0 * l + 1.0) / (4.0 * std::numbers::pi)) * clamped_cosine_factor(l);
}

void irradiance_coeffs(const double* L, int order, double* E, int channels) {
  PRT_ASSERT(order >= 0 && channels >= 1, "irradiance_coeffs: order >= 0, channels >= 1");
  for (int l = 0; l <= order; ++l) {
    const double a = clamped_cosine_factor(l);
    for (int k = sh_index(l, -l); k <= sh_index(l, l); ++k)
      for (int c = 0; c < channels; ++c) E[k * channels + c] = a * L[k * channels + c];
  }
}

double eval_irradiance(const double* E, int order, const glm::dvec3& n) {
  return eval_sh_sum(order, E, n);
}

IrradianceMatrixConstants irradiance_matrix_constants() {
  const double pi = std::numbers::pi;
  return {std::sqrt(15.0 * pi) / 16.0, std::sqrt(3.0 * pi) / 6.0, 3.0 * std::sqrt(5.0 * pi) / 16.0,
          std::sqrt(pi) / 2.0, std::sqrt(5.0 * pi) / 16.0};
}

glm::dmat4 irradiance_matrix(const double* L, int stride) {
  auto at = [&](int l, int m) { return L[std::ptrdiff_t{sh_index(l, m)} * stride]; };
  // [RH01a]'s basis has no Condon–Shortley phase: negate our m = ±1 coefficients.
  const double L00 = at(0, 0), L1m1 = -at(1, -1), L10 = at(1, 0), L11 = -at(1, 1);
  const double L2m2 = at(2, -2), L2m1 = -at(2, -1), L20 = at(2, 0), L21 = -at(2, 1);
  const double L22 = at(2, 2);
  const IrradianceMatrixConstants c = irradiance_matrix_constants();
  // [RH01a, eq. 12]; symmetric, so glm's column-major order does not matter.
  return glm::dmat4(c.c1 * L22, c.c1 * L2m2, c.c1 * L21, c.c2 * L11,     //
                    c.c1 * L2m2, -c.c1 * L22, c.c1 * L2m1, c.c2 * L1m1,  //
                    c.c1 * L21, c.c1 * L2m1, c.c3 * L20, c.c2 * L10,     //
                    c.c2 * L11, c.c2 * L1m1, c.c2 * L10, c.c4 * L00 - c.c5 * L20);
}

double eval_irradiance_matrix(const glm::dmat4& M, const glm::dvec3& n) {
  const glm::dvec4 v(n, 1.0);
  double sum = 0;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) sum += v[r] * M[c][r] * v[c];
  return sum;
}

void zonal_rotate(const double* zonal, int order, const glm::dvec3& dir, double* out) {
  PRT_ASSERT(order >= 0, "zonal_rotate: order >= 0");
  eval_sh(order, dir, out);
  for (int l = 0; l <= order; ++l) {
    const double s = std::sqrt(4.0 * std::numbers::pi / (2.0 * l + 1.0)) * zonal[l];
    for (int k = sh_index(l, -l); k <= sh_index(l, l); ++k) out[k] *= s;
  }
}

}  // namespace prt
