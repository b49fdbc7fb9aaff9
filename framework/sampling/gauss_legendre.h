// prtlab/sampling/gauss_legendre.h — the n-point Gauss–Legendre rule on [−1, 1].
//
// References
//   [AS64]    M. Abramowitz, I. Stegun, "Handbook of Mathematical Functions" (1964), 25.4.29
//             (nodes = the roots of P_n, weights w_i = 2 / ((1 − x_i²) P_n'(x_i)²)).
//   [Press07] W. H. Press et al., "Numerical Recipes", 3rd ed., §4.6 (gauleg: Newton on P_n
//             from the guess cos(π(i + 3/4)/(n + 1/2)), P_n by Bonnet's recurrence).
//
//   ∫_{−1}^{1} f(x) dx ≈ Σ_i w_i f(x_i), exact for polynomials of degree ≤ 2n − 1.
// Nodes ascending (x_0 < … < x_{n−1}), mirrored exactly: x_{n−1−i} = −x_i, equal weights; the
// middle node of odd n is 0. Newton converges to machine precision in a few steps for the n
// used in prtlab (≤ a few hundred); a cap of 100 steps keeps a bad n from looping.
// Used by glossy/phong_lobe.cpp (zonal projection) and by the SH tests (sh/tests/quadrature.h).
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace prt {

/// Nodes x and weights w of the n-point rule on [−1, 1] (n ≥ 1), as above.
inline void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(static_cast<size_t>(n), 0.0);
  w.assign(static_cast<size_t>(n), 0.0);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)),
           dp = 0;  // [Press07] initial guess
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;  // P_0, P_1 → P_{n−1}, P_n
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);  // P_n'(z) from P_n and P_{n−1}
      const double dz = p1 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-16) break;
    }
    x[static_cast<size_t>(i)] = -z;
    x[static_cast<size_t>(n - 1 - i)] = z;
    w[static_cast<size_t>(i)] = w[static_cast<size_t>(n - 1 - i)] =
        2.0 / ((1.0 - z * z) * dp * dp);  // [AS64]
  }
}

}  // namespace prt
