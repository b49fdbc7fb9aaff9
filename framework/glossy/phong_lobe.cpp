// prtlab/glossy/phong_lobe.cpp — Phong lobe moments, zonal coefficients and the quadrature path.
#include "glossy/phong_lobe.h"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "sampling/gauss_legendre.h"

namespace prt {
namespace {

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

void check_albedo(double albedo) {
  if (!(albedo >= 0.0 && albedo < 1.0))
    throw InputError("", "albedo", "must be in [0, 1), got " + num(albedo));
}

/// Ĝ_l → G_l for every band.
void fill_zonal_from_factors(GlossyLobe& lobe) {
  lobe.zonal.resize(lobe.factors.size());
  for (size_t l = 0; l < lobe.factors.size(); ++l)
    lobe.zonal[l] = std::sqrt((2.0 * double(l) + 1.0) / (4.0 * std::numbers::pi)) * lobe.factors[l];
}

}  // namespace

double legendre_p(int l, double t) {
  PRT_ASSERT(l >= 0, "legendre_p: l >= 0");
  if (l == 0) return 1.0;
  double p0 = 1.0, p1 = t;
  for (int k = 2; k <= l; ++k) {
    const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;  // Bonnet
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

double phong_moment(int l, double s) {
  PRT_ASSERT(l >= 0 && s >= 0.0, "phong_moment: l >= 0, s >= 0");
  double i = (l % 2 == 0) ? 1.0 / (s + 1.0) : 1.0 / (s + 2.0);  // I_0 or I_1
  for (int j = (l % 2 == 0) ? 2 : 3; j <= l; j += 2)
    i *= (s - j + 2.0) / (s + j + 1.0);  // Note [1]
  return i;
}

GlossyLobe make_phong_lobe(double albedo, double exponent, int order) {
  check_albedo(albedo);
  if (!(exponent >= 0.0 && exponent <= kMaxPhongExponent))
    throw InputError("", "exponent",
                     "must be in [0, " + num(kMaxPhongExponent) + "], got " + num(exponent));
  PRT_ASSERT(order >= 0, "make_phong_lobe: order >= 0");
  GlossyLobe lobe;
  lobe.albedo = albedo;
  lobe.exponent = exponent;
  lobe.factors.resize(static_cast<size_t>(order) + 1);
  for (int l = 0; l <= order; ++l)  // Ĝ_l = ρ_s (s+2) I_l(s)
    lobe.factors[static_cast<size_t>(l)] = albedo * (exponent + 2.0) * phong_moment(l, exponent);
  fill_zonal_from_factors(lobe);
  return lobe;
}

GlossyLobe make_lambert_lobe(double albedo, int order) {
  check_albedo(albedo);
  PRT_ASSERT(order >= 0, "make_lambert_lobe: order >= 0");
  GlossyLobe lobe;
  lobe.albedo = albedo;
  lobe.exponent = -1.0;
  lobe.factors.assign(static_cast<size_t>(order) + 1, 0.0);
  lobe.factors[0] = 4.0 * albedo;  // Ĝ_0 = √(4π)·G_0 = √(4π)·(ρ/π)·√(4π) = 4ρ
  fill_zonal_from_factors(lobe);
  return lobe;
}

double eval_phong_lobe(double albedo, double exponent, double t) {
  if (t < 0.0) return 0.0;  // std::pow(0, 0) = 1: the s = 0 lobe is 1/π on the closed hemisphere
  return albedo * (exponent + 2.0) / (2.0 * std::numbers::pi) * std::pow(t, exponent);
}

double eval_lobe_truncated(const GlossyLobe& lobe, double t) {
  double sum = 0.0, p0 = 1.0, p1 = t;
  for (int l = 0; l <= lobe.order(); ++l) {
    double p = p0;  // P_l(t)
    if (l == 1) p = p1;
    if (l >= 2) {
      p = ((2.0 * l - 1.0) * t * p1 - (l - 1.0) * p0) / l;
      p0 = p1;
      p1 = p;
    }
    sum += lobe.zonal[static_cast<size_t>(l)] *
           std::sqrt((2.0 * l + 1.0) / (4.0 * std::numbers::pi)) * p;
  }
  return sum;
}

std::vector<double> project_zonal_quadrature(const std::function<double(double)>& g, int order,
                                             int nodes) {
  PRT_ASSERT(order >= 0 && nodes >= 1, "project_zonal_quadrature: order >= 0, nodes >= 1");
  std::vector<double> x, w;
  gauss_legendre(nodes, x, w);
  std::vector<long double> sum(static_cast<size_t>(order) + 1, 0.0L);
  for (int panel = 0; panel < 2; ++panel) {  // [−1, 0] and [0, 1]: t = (x − 1)/2 or (x + 1)/2
    for (size_t i = 0; i < x.size(); ++i) {
      const double t = panel == 0 ? 0.5 * (x[i] - 1.0) : 0.5 * (x[i] + 1.0);
      const double gw = g(t) * 0.5 * w[i];
      for (int l = 0; l <= order; ++l) sum[static_cast<size_t>(l)] += gw * legendre_p(l, t);
    }
  }
  std::vector<double> zonal(sum.size());
  for (int l = 0; l <= order; ++l)
    zonal[static_cast<size_t>(l)] = static_cast<double>(
        2.0L * std::numbers::pi * std::sqrt((2.0L * l + 1.0L) / (4.0L * std::numbers::pi)) *
        sum[static_cast<size_t>(l)]);
  return zonal;
}

}  // namespace prt
