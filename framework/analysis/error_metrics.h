// prtlab/analysis/error_metrics.h — the error measures and small tools every sweep shares.
//
// Conventions used in the report (docs/report.md):
//   * relative RMS error  ‖t − r‖₂ / ‖r‖₂ over all entries (coefficients, normals or pixels);
//     scale-free, so one plot can hold envmaps whose radiance differs by 1e4.
//   * power-law fit  log y = s·log x + b by least squares: s is the "slope" the report quotes
//     (−2 for exact texel quadrature against face resolution N, −1/2 for plain Monte Carlo
//     against the sample count).
//   * luminance  Rec. 709 weights (0.2126, 0.7152, 0.0722) of linear RGB.
//   * directions  fibonacci_sphere(n): deterministic, near-uniform points for evaluating a
//     function "everywhere" (minima, RMS over normals) without randomness.
#pragma once

#include <chrono>
#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

namespace prt {

/// Wall-clock seconds since construction (steady clock).
class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};

/// ‖t − r‖₂ / ‖r‖₂ over n entries; ‖t − r‖₂ if ‖r‖ = 0.
double relative_rms_error(const double* test, const double* ref, size_t n);
double relative_rms_error(const std::vector<double>& test, const std::vector<double>& ref);
/// √(mean (t − r)²).
double rms_difference(const double* test, const double* ref, size_t n);
/// max |t − r|.
double max_abs_difference(const double* test, const double* ref, size_t n);

/// Least-squares fit of log y = slope·log x + intercept (natural logs). Points with x ≤ 0 or
/// y ≤ 0 are skipped; fewer than two usable points → slope = intercept = NaN.
struct PowerLawFit {
  double slope = 0, intercept = 0;
};
PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y);

/// Rec. 709 luminance of linear RGB.
double luminance(const glm::dvec3& rgb);

/// n ≥ 1 points of the golden-angle spiral on the unit sphere (z_i = 1 − (2i+1)/n): each
/// covers ≈ 4π/n sr. Deterministic.
std::vector<glm::dvec3> fibonacci_sphere(size_t n);

}  // namespace prt
