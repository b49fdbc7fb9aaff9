// Gauss–Legendre quadrature for the SH tests: exact for polynomials of degree ≤ 2n−1, computed
// here by Newton's method on P_n (Bonnet's recurrence), independent of the code under test.
#pragma once

#include <cmath>
#include <vector>

namespace prt::test {

/// Nodes x and weights w of the n-point rule on [−1, 1].
inline void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

/// Legendre polynomial P_l(t) by Bonnet's recurrence.
inline double legendre(int l, double t) {
  double p0 = 1, p1 = t;
  if (l == 0) return 1;
  for (int k = 2; k <= l; ++k) {
    const double p = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p;
  }
  return p1;
}

}  // namespace prt::test
