// Quadrature helpers for the SH tests, independent of the code under test (sh/): the
// Gauss–Legendre rule of sampling/gauss_legendre.h (exact for polynomials of degree ≤ 2n−1,
// Newton on P_n; header-only, so test_sh links nothing more) and P_l by Bonnet's recurrence.
#pragma once

#include <cmath>
#include <vector>

#include "sampling/gauss_legendre.h"

namespace prt::test {

/// Nodes x and weights w of the n-point rule on [−1, 1] (sampling/gauss_legendre.h).
using prt::gauss_legendre;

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
