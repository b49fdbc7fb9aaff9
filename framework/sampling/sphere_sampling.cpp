// prtlab/sampling/sphere_sampling.cpp — warps and stratified sets.
#include "sampling/sphere_sampling.h"

#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "sampling/pcg32.h"

namespace prt {
namespace {

glm::dvec3 from_cos_phi(double z, double phi) {
  // sinθ = √((1−z)(1+z)): exact near the poles, where √(1−z²) loses half the digits.
  const double s = std::sqrt(std::max(0.0, (1.0 - z) * (1.0 + z)));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

void check_count(size_t n) {
  if (n == 0) throw InputError("", "samples", "must be >= 1, got 0");
  if (n > size_t(1) << 40) throw InputError("", "samples", "too many: " + std::to_string(n));
}

/// Calls f(u) for the jittered point of every stratum, row-major.
template <typename F>
void for_each_stratum(size_t n, uint64_t seed, uint64_t stream, F&& f) {
  const StrataGrid g = strata_grid(n);
  Pcg32 rng(seed, stream);
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j) {
      const double xi1 = rng.next_double(), xi2 = rng.next_double();
      f(glm::dvec2((i + xi1) / g.rows, (j + xi2) / g.cols));
    }
  }
}

}  // namespace

StrataGrid strata_grid(size_t n) {
  check_count(n);
  size_t rows = static_cast<size_t>(std::sqrt(static_cast<double>(n)));
  while (rows * rows > n) --rows;  // exact floor(√n) despite sqrt rounding
  while ((rows + 1) * (rows + 1) <= n) ++rows;
  while (n % rows != 0) --rows;
  return {static_cast<int>(rows), static_cast<int>(n / rows)};
}

glm::dvec3 square_to_uniform_sphere(const glm::dvec2& u) {
  return from_cos_phi(1.0 - 2.0 * u.x, 2.0 * std::numbers::pi * u.y);
}

double uniform_sphere_pdf() { return 1.0 / (4.0 * std::numbers::pi); }

glm::dvec3 square_to_uniform_hemisphere(const glm::dvec2& u) {
  return from_cos_phi(std::max(1.0 - u.x, kMinHemisphereCos), 2.0 * std::numbers::pi * u.y);
}

double uniform_hemisphere_pdf() { return 1.0 / (2.0 * std::numbers::pi); }

glm::dvec3 square_to_cosine_hemisphere(const glm::dvec2& u) {
  return from_cos_phi(std::max(std::sqrt(1.0 - u.x), kMinHemisphereCos),
                      2.0 * std::numbers::pi * u.y);
}

double cosine_hemisphere_pdf(double cos_theta) {
  return std::max(cos_theta, 0.0) / std::numbers::pi;
}

void orthonormal_basis(const glm::dvec3& n, glm::dvec3& t, glm::dvec3& b) {
  // [Duff17, Listing 3]: branch-free except the sign, no singularity at n = −Z.
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z);
  const double c = n.x * n.y * a;
  t = glm::dvec3(1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = glm::dvec3(c, sign + n.y * n.y * a, -n.y);
}

std::vector<glm::dvec3> sample_sphere_stratified(size_t n, uint64_t seed) {
  check_count(n);
  std::vector<glm::dvec3> out;
  out.reserve(n);
  for_each_stratum(n, seed, kSphereStream,
                   [&](const glm::dvec2& u) { out.push_back(square_to_uniform_sphere(u)); });
  return out;
}

std::vector<glm::dvec3> sample_hemisphere_stratified(size_t n, const glm::dvec3& normal,
                                                     uint64_t seed, HemisphereDensity density) {
  check_count(n);
  const double len = glm::length(normal);
  if (!(std::abs(len - 1.0) <= 1e-6)) {  // also rejects NaN
    throw InputError("", "normal", "must be unit length, got length " + std::to_string(len));
  }
  const glm::dvec3 nn = normal / len;
  glm::dvec3 t, b;
  orthonormal_basis(nn, t, b);
  std::vector<glm::dvec3> out;
  out.reserve(n);
  for_each_stratum(n, seed, kHemisphereStream, [&](const glm::dvec2& u) {
    const glm::dvec3 l = density == HemisphereDensity::Cosine ? square_to_cosine_hemisphere(u)
                                                              : square_to_uniform_hemisphere(u);
    out.push_back(l.x * t + l.y * b + l.z * nn);
  });
  return out;
}

}  // namespace prt
