// prtlab/sh/sh_rotation.cpp — [Ivanic96] recurrences with the [Ivanic98] corrections.
#include "sh/sh_rotation.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/error.h"
#include "sh/sh.h"

namespace prt {
namespace {

/// A band matrix addressed with centred indices as in [Ivanic96]: (m, n) ∈ [−l, l]².
struct BandView {
  const double* d;
  int l;
  double operator()(int m, int n) const { return d[(m + l) * (2 * l + 1) + (n + l)]; }
};

/// [Ivanic96] Table 2, P: band 1 entry (i, ·) times band l−1 entry (a, ·), with the b = ±l
/// cases that reach outside band l−1.
double P(int i, int a, int b, int l, const BandView& r1, const BandView& rp) {
  if (b == l) return r1(i, 1) * rp(a, l - 1) - r1(i, -1) * rp(a, -l + 1);
  if (b == -l) return r1(i, 1) * rp(a, -l + 1) + r1(i, -1) * rp(a, l - 1);
  return r1(i, 0) * rp(a, b);
}

/// [Ivanic96] Table 2, U: the same for m = 0, m > 0 and m < 0.
double U(int m, int n, int l, const BandView& r1, const BandView& rp) {
  return P(0, m, n, l, r1, rp);
}

/// [Ivanic96] Table 2, V. The m < 0 case is printed differently in [Ivanic96] and [Ivanic98]
/// (google/spherical-harmonics documents the discrepancy); the form used here,
/// P(1, m+1)·(1−δ_{m,−1}) + P(−1, −m−1)·√(1+δ_{m,−1}), mirrors m > 0 and yields the √2 of the
/// m = ±1 case. The projection and composition tests confirm it at every band.
double V(int m, int n, int l, const BandView& r1, const BandView& rp) {
  if (m == 0) return P(1, 1, n, l, r1, rp) + P(-1, -1, n, l, r1, rp);
  if (m > 0) {
    const bool d1 = m == 1;
    return P(1, m - 1, n, l, r1, rp) * (d1 ? std::sqrt(2.0) : 1.0) -
           (d1 ? 0.0 : P(-1, -m + 1, n, l, r1, rp));
  }
  const bool d1 = m == -1;
  return (d1 ? 0.0 : P(1, m + 1, n, l, r1, rp)) +
         P(-1, -m - 1, n, l, r1, rp) * (d1 ? std::sqrt(2.0) : 1.0);
}

/// [Ivanic96] Table 2, W (only called where its coefficient w ≠ 0, i.e. |m| < l − 1, m ≠ 0).
double W(int m, int n, int l, const BandView& r1, const BandView& rp) {
  if (m > 0) return P(1, m + 1, n, l, r1, rp) + P(-1, -m - 1, n, l, r1, rp);
  return P(1, m - 1, n, l, r1, rp) - P(-1, -m + 1, n, l, r1, rp);
}

/// Element (m, n) of band l ≥ 2: u·U + v·V + w·W, [Ivanic96] Table 1 (coefficients).
double band_element(int m, int n, int l, const BandView& r1, const BandView& rp) {
  const int am = std::abs(m);
  const double d = m == 0 ? 1.0 : 0.0;
  const double denom = std::abs(n) == l ? 2.0 * l * (2.0 * l - 1.0) : double(l + n) * (l - n);
  const double u = std::sqrt(double(l + m) * (l - m) / denom);
  const double v = 0.5 * std::sqrt((1.0 + d) * (l + am - 1.0) * (l + am) / denom) * (1.0 - 2.0 * d);
  const double w = -0.5 * std::sqrt(double(l - am - 1) * (l - am) / denom) * (1.0 - d);
  // A zero coefficient is exactly 0.0 (integer product under the sqrt), and then the matching
  // U/V/W would index outside band l−1: skip it.
  double sum = 0;
  if (u != 0.0) sum += u * U(m, n, l, r1, rp);
  if (v != 0.0) sum += v * V(m, n, l, r1, rp);
  if (w != 0.0) sum += w * W(m, n, l, r1, rp);
  return sum;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

void check_rotation(const glm::dmat3& R) {
  double worst = 0;
  const glm::dmat3 g = glm::transpose(R) * R;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) worst = std::max(worst, std::abs(g[c][r] - (c == r ? 1.0 : 0.0)));
  const double det = glm::determinant(R);
  if (!(worst <= 1e-6) || !(std::abs(det - 1.0) <= 1e-6)) {  // also rejects NaN
    throw InputError(
        "", "rotation",
        "not a proper rotation: max |RᵀR − I| = " + fmt(worst) + ", det = " + fmt(det));
  }
}

}  // namespace

ShRotation::ShRotation(const glm::dmat3& R, int order) : order_(order) {
  if (order < 0) throw InputError("", "order", "must be >= 0, got " + std::to_string(order));
  check_rotation(R);
  size_t total = 0;
  for (int l = 0; l <= order; ++l) {
    offsets_.push_back(total);
    total += static_cast<size_t>((2 * l + 1) * (2 * l + 1));
  }
  data_.assign(total, 0.0);
  data_[0] = 1.0;
  if (order == 0) return;
  // Band 1: D_1[i][j] = s_i s_j R(p_i, p_j), p = (y, z, x), s = (−1, +1, −1) — the CS signs
  // of Y_1^{-1} = −c·y, Y_1^0 = c·z, Y_1^1 = −c·x (sh.h). glm: R(row, col) = R[col][row].
  const int p[3] = {1, 2, 0};
  const double s[3] = {-1, 1, -1};
  double* b1 = data_.data() + offsets_[1];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b1[i * 3 + j] = s[i] * s[j] * R[p[j]][p[i]];
  const BandView r1{b1, 1};
  for (int l = 2; l <= order; ++l) {
    const BandView rp{data_.data() + offsets_[l - 1], l - 1};
    double* out = data_.data() + offsets_[l];
    const int n2 = 2 * l + 1;
    for (int m = -l; m <= l; ++m)
      for (int n = -l; n <= l; ++n) out[(m + l) * n2 + (n + l)] = band_element(m, n, l, r1, rp);
  }
}

const double* ShRotation::band(int l) const {
  PRT_ASSERT(l >= 0 && l <= order_, "ShRotation::band: l out of range");
  return data_.data() + offsets_[static_cast<size_t>(l)];
}

double ShRotation::element(int l, int m, int n) const {
  PRT_ASSERT(std::abs(m) <= l && std::abs(n) <= l, "ShRotation::element: |m|, |n| <= l");
  return band(l)[(m + l) * (2 * l + 1) + (n + l)];
}

void ShRotation::apply_strided(const double* in, double* out, int channels) const {
  std::vector<double> tmp(static_cast<size_t>(2 * order_ + 1) * channels);
  for (int l = 0; l <= order_; ++l) {
    const double* d = band(l);
    const int n2 = 2 * l + 1, k0 = sh_index(l, -l);
    for (int i = 0; i < n2; ++i) {
      for (int c = 0; c < channels; ++c) {
        double sum = 0;
        for (int j = 0; j < n2; ++j) sum += d[i * n2 + j] * in[(k0 + j) * channels + c];
        tmp[size_t(i) * size_t(channels) + size_t(c)] = sum;
      }
    }
    // Written after the band is complete, so in == out works.
    for (int i = 0; i < n2 * channels; ++i) out[k0 * channels + i] = tmp[static_cast<size_t>(i)];
  }
}

void ShRotation::apply(const double* in, double* out) const { apply_strided(in, out, 1); }

void ShRotation::apply_rgb(const double* in, double* out) const { apply_strided(in, out, 3); }

std::vector<double> ShRotation::apply(const std::vector<double>& in, int channels) const {
  if ((channels != 1 && channels != 3) ||
      in.size() != static_cast<size_t>(sh_count(order_)) * static_cast<size_t>(channels)) {
    throw InputError("", "coefficients",
                     "expected " + std::to_string(sh_count(order_)) + " x " +
                         std::to_string(channels) + " values, got " + std::to_string(in.size()));
  }
  std::vector<double> out(in.size());
  apply_strided(in.data(), out.data(), channels);
  return out;
}

glm::dmat3 rotation_from_euler_xyz_deg(const glm::dvec3& deg) {
  const glm::dvec3 r = deg * (std::numbers::pi / 180.0);
  const double cx = std::cos(r.x), sx = std::sin(r.x), cy = std::cos(r.y), sy = std::sin(r.y);
  const double cz = std::cos(r.z), sz = std::sin(r.z);
  // glm's constructor takes columns; each literal below is written column by column.
  const glm::dmat3 rx(1, 0, 0, 0, cx, sx, 0, -sx, cx);
  const glm::dmat3 ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy);
  const glm::dmat3 rz(cz, sz, 0, -sz, cz, 0, 0, 0, 1);
  return rz * ry * rx;
}

}  // namespace prt
