// Tests for envmap/texel_weights.h against an independent numerical integral of each texel.
#include "envmap/texel_weights.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace prt {
namespace {

// Gauss–Legendre nodes and weights on [−1, 1] by Newton's method on P_n, in long double.
struct GaussLegendre {
  std::vector<long double> x, w;
  explicit GaussLegendre(int n) : x(n), w(n) {
    const long double pi = std::numbers::pi_v<long double>;
    for (int i = 0; i < n; ++i) {
      long double z = std::cos(pi * (i + 0.75L) / (n + 0.5L)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        long double p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const long double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-19L) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};

// ∫∫ dx dy / (1 + x² + y²)^{3/2} over [x0,x1]×[y0,y1] (the solid angle on the plane z = 1).
// 32×32 nodes: the integrand's nearest complex singularity is ≥ 1 away from any texel, so the
// quadrature error is below 1e-24 even for a whole face (Bernstein ellipse ρ ≥ 2.4, ρ^−64).
long double texel_integral(long double x0, long double x1, long double y0, long double y1) {
  static const GaussLegendre gl(32);
  long double sum = 0;
  const long double hx = (x1 - x0) / 2, cx = (x1 + x0) / 2, hy = (y1 - y0) / 2, cy = (y1 + y0) / 2;
  for (size_t i = 0; i < gl.x.size(); ++i)
    for (size_t j = 0; j < gl.x.size(); ++j) {
      const long double x = cx + hx * gl.x[i], y = cy + hy * gl.x[j];
      const long double r2 = 1 + x * x + y * y;
      sum += gl.w[i] * gl.w[j] / (r2 * std::sqrt(r2));
    }
  return sum * hx * hy;
}

// The float evaluation of the same formula, to show that the per-texel test catches it.
float texel_solid_angle_float(int row, int col, int res) {
  auto f = [](float x, float y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0f)); };
  const float x0 = 2.0f * col / res - 1, x1 = 2.0f * (col + 1) / res - 1;
  const float y0 = 2.0f * row / res - 1, y1 = 2.0f * (row + 1) / res - 1;
  return f(x0, y0) - f(x0, y1) - f(x1, y0) + f(x1, y1);
}

// Compensated (Neumaier) sum, so that the test measures the weights, not the summation.
double neumaier_sum(const std::vector<double>& v) {
  double s = 0, c = 0;
  for (double x : v) {
    const double t = s + x;
    c += std::fabs(s) >= std::fabs(x) ? (s - t) + x : (x - t) + s;
    s = t;
  }
  return s + c;
}

TEST(TexelWeights, WholeFaceIsOneSixthOfTheSphere) {
  EXPECT_NEAR(cube_texel_solid_angle(0, 0, 1), 4 * std::numbers::pi / 6, 1e-15);
  EXPECT_NEAR(static_cast<double>(texel_integral(-1, 1, -1, 1)), 4 * std::numbers::pi / 6, 1e-15);
}

TEST(TexelWeights, CubeSumsTo4PiAtEveryResolution) {
  // 1e-13 relative: the per-texel error bound (2.5e-16 sr) times √(6N²) texels is 3e-13 sr at
  // N = 512, i.e. 2.5e-14 relative; 1e-13 leaves a factor 4.
  for (int n : {1, 8, 64, 512}) {
    const std::vector<double> w = cube_face_weights(n);
    ASSERT_EQ(w.size(), static_cast<size_t>(n) * n);
    const double sum = 6 * neumaier_sum(w);
    EXPECT_NEAR(sum / (4 * std::numbers::pi), 1.0, 1e-13) << "N = " << n;
  }
}

TEST(TexelWeights, EveryTexelMatchesANumericalIntegral) {
  // Per-texel relative tolerance 4e-16·N²: the cancellation bound of the header
  // (2.5e-16 sr absolute over a smallest texel of 4/(N²·5.2) sr is 3.3e-16·N²), rounded up.
  for (int n : {1, 8, 64, 512}) {
    const std::vector<double> w = cube_face_weights(n);
    const double tol = 4e-16 * n * n + 1e-15;
    double worst = 0;
    const int step = n > 64 ? 7 : 1;  // N = 512: every 7th row and column (37k texels)
    for (int r = 0; r < n; r += step)
      for (int c = 0; c < n; c += step) {
        const long double x0 = -1 + 2.0L * c / n, x1 = -1 + 2.0L * (c + 1) / n;
        const long double y0 = -1 + 2.0L * r / n, y1 = -1 + 2.0L * (r + 1) / n;
        const double ref = static_cast<double>(texel_integral(x0, x1, y0, y1));
        const double rel = std::fabs(w[static_cast<size_t>(r) * n + c] - ref) / ref;
        worst = std::max(worst, rel);
        EXPECT_NEAR(cube_texel_solid_angle(r, c, n), w[static_cast<size_t>(r) * n + c], 1e-20);
      }
    EXPECT_LT(worst, tol) << "N = " << n;
  }
}

TEST(TexelWeights, FloatEvaluationFailsThePerTexelTestButNotTheSum) {
  // Evidence for the note in texel_weights.h: at N = 512 the float formula's sum is close to 4π
  // while single texels are off by percent.
  const int n = 512;
  double worst = 0, sum = 0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double ref = cube_texel_solid_angle(r, c, n);
      const double fl = texel_solid_angle_float(r, c, n);
      worst = std::max(worst, std::fabs(fl - ref) / ref);
      sum += fl;
    }
  EXPECT_LT(std::fabs(6 * sum / (4 * std::numbers::pi) - 1), 1e-5);
  EXPECT_GT(worst, 1e-3);
}

TEST(TexelWeights, CentreJacobianApproximationOvershoots) {
  // ΔΩ ≈ (2/N)²/(1+x²+y²)^{3/2} at the texel centre: the sum exceeds 4π (anchors: 3.8e-3 at N=8).
  const int n = 8;
  double sum = 0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = -1 + (2.0 * c + 1) / n, y = -1 + (2.0 * r + 1) / n;
      sum += 6 * 4.0 / (n * n) / std::pow(1 + x * x + y * y, 1.5);
    }
  const double excess = sum / (4 * std::numbers::pi) - 1;
  EXPECT_GT(excess, 3e-3);
  EXPECT_LT(excess, 5e-3);
}

TEST(TexelWeights, CornerTexelsAreSmallerThanCentreTexels) {
  const int n = 64;
  const double corner = cube_texel_solid_angle(0, 0, n), centre = cube_texel_solid_angle(32, 32, n);
  // Ratio → (1+2)^{3/2} = 5.196 as N → ∞ (Jacobian at corner vs centre).
  EXPECT_NEAR(centre / corner, std::pow(3.0, 1.5), 0.3);
}

TEST(TexelWeights, LatLongBandsSumTo4PiAndMatchTheDifferenceForm) {
  for (int h : {1, 2, 7, 64, 512, 4096}) {
    const int w = 2 * h;
    const std::vector<double> rows = latlong_row_weights(w, h);
    EXPECT_NEAR(w * neumaier_sum(rows) / (4 * std::numbers::pi), 1.0, 1e-13) << "H = " << h;
    for (int j = 0; j < h; ++j) {
      // Difference form in long double (independent of the product form used by the code).
      const long double pi = std::numbers::pi_v<long double>;
      const long double diff = (2 * pi / w) * (std::cos(pi * j / h) - std::cos(pi * (j + 1) / h));
      EXPECT_NEAR(rows[j] / static_cast<double>(diff), 1.0, 1e-12) << "H = " << h << " row " << j;
    }
  }
}

TEST(TexelWeights, MidpointSineWeightsDoNotSumTo4Pi) {
  // Why the band form: sin θ_c Δθ Δφ is short of 4π by ~π²/(24 H²) relative.
  const int h = 8, w = 16;
  double sum = 0;
  for (int j = 0; j < h; ++j)
    sum += w * std::sin(std::numbers::pi * (j + 0.5) / h) * (std::numbers::pi / h) *
           (2 * std::numbers::pi / w);
  EXPECT_GT(std::fabs(sum / (4 * std::numbers::pi) - 1), 1e-3);
}

}  // namespace
}  // namespace prt
