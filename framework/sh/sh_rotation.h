// prtlab/sh/sh_rotation.h — rotating SH coefficient vectors by a 3×3 rotation, any order.
//
// References
//   [Ivanic96]  J. Ivanic, K. Ruedenberg, "Rotation Matrices for Real Spherical Harmonics.
//               Direct Determination by Recursion", J. Phys. Chem. 100 (1996) 6342–6347,
//               Tables 1 and 2 (p. 6346).
//   [Ivanic98]  Additions and corrections to [Ivanic96], J. Phys. Chem. A 102 (1998) 9099–9100.
//   [Green03]   R. Green, "Spherical Harmonic Lighting: The Gritty Details", GDC 2003, §rotation.
//
// Convention (one, used everywhere): rotating the *environment* by R means
//     L'(ω) = L(R⁻¹ ω)        (the light that came from ω now comes from R ω),
// and ShRotation(R) maps the coefficients of L to those of L':  L'_l = D_l(R) · L_l per band,
// with D_l(R)[m][n] = the matrix that also satisfies Y_l(R ω) = D_l(R) Y_l(ω) (orthogonal, so
// equivalently Y_l(R⁻¹ω) = D_l(R)ᵀ Y_l(ω)). Composition: D(R_a R_b) = D(R_a) D(R_b).
// Band 0 is the identity; band 1 is R itself with the axes permuted to the SH order (y, z, x)
// and the Condon–Shortley signs (−, +, −) applied on both sides: D_1[i][j] = s_i s_j R[p_i][p_j].
// Bands l ≥ 2 follow from band 1 and band l−1 by [Ivanic96]'s recurrences with [Ivanic98]'s
// corrections. They are derived for SH without the CS phase; the phase is (−1)^m per function,
// so D changes by (−1)^{m+n}, and every term of the recurrence couples indices with the same
// parity — the recurrence holds unchanged once band 1 carries the CS signs.
//
// Accuracy (measured, double, one random rotation; tests/sh_rotation_test.cpp prints it):
// max |D Dᵀ − I| = 6e-15 at l = 10, 2e-14 at l = 30, 4e-12 at l = 60 — the recurrence's error
// grows with l; past l ≈ 60 check it for your use.
// Cost: O(order³) to build, O(order³) to apply (Σ (2l+1)²).
#pragma once

#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace prt {

/// The block-diagonal SH rotation of order `order` (bands 0..order) for one 3×3 rotation.
class ShRotation {
 public:
  /// R: a proper rotation (RᵀR = I and det R = +1 within 1e-6), else InputError
  /// (field "rotation"). glm is column-major: R[c][r] is row r, column c. order ≥ 0.
  ShRotation(const glm::dmat3& R, int order);

  int order() const { return order_; }
  /// Band l's (2l+1)×(2l+1) matrix, row-major, rows m and columns n in −l..l:
  /// band(l)[(m+l)*(2l+1) + (n+l)] = D_l[m][n].
  const double* band(int l) const;
  /// D_l[m][n], −l ≤ m, n ≤ l.
  double element(int l, int m, int n) const;

  /// out = D · in for one channel: sh_count(order) coefficients. in == out is allowed.
  void apply(const double* in, double* out) const;
  /// The same for interleaved RGB: in[k*3 + c] (K rows of 3, row-major), K = sh_count(order).
  void apply_rgb(const double* in, double* out) const;
  /// Convenience: rotate a whole vector whose size is sh_count(order) (× channels: 1 or 3).
  std::vector<double> apply(const std::vector<double>& in, int channels = 1) const;

 private:
  int order_;
  std::vector<double> data_;     // bands back to back
  std::vector<size_t> offsets_;  // start of band l in data_
  void apply_strided(const double* in, double* out, int channels) const;
};

/// The rotation of the scene's "light_rotation_deg": Euler angles in degrees about the world
/// X, then Y, then Z axes (extrinsic), i.e. R = Rz(deg.z) · Ry(deg.y) · Rx(deg.x), each a
/// right-handed (counter-clockwise looking down the axis) rotation. glm column-major.
glm::dmat3 rotation_from_euler_xyz_deg(const glm::dvec3& deg);

}  // namespace prt
