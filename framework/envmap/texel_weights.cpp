#include "envmap/texel_weights.h"

#include <cmath>
#include <numbers>

#include "core/error.h"

namespace prt {

namespace {}

double face_rect_solid_angle(double x, double y) {
  return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0));
}

double cube_texel_solid_angle(int row, int col, int res) {
  PRT_ASSERT(res > 0 && row >= 0 && row < res && col >= 0 && col < res,
             "cube_texel_solid_angle: texel outside the face");
  // Corners in face coordinates. 2j/res − 1 is exact for power-of-two res.
  const double x0 = 2.0 * col / res - 1.0, x1 = 2.0 * (col + 1) / res - 1.0;
  const double y0 = 2.0 * row / res - 1.0, y1 = 2.0 * (row + 1) / res - 1.0;
  // Inclusion–exclusion of four centre-anchored rectangles (diagram in the header).
  return face_rect_solid_angle(x0, y0) - face_rect_solid_angle(x0, y1) -
         face_rect_solid_angle(x1, y0) + face_rect_solid_angle(x1, y1);
}

std::vector<double> cube_face_weights(int res) {
  PRT_ASSERT(res > 0, "cube_face_weights: res must be positive");
  // f at the (res+1)² grid corners once, then the four-term differences.
  const size_t n = static_cast<size_t>(res) + 1;
  std::vector<double> f(n * n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      f[i * n + j] = face_rect_solid_angle(2.0 * static_cast<double>(j) / res - 1.0,
                                           2.0 * static_cast<double>(i) / res - 1.0);
  std::vector<double> w(static_cast<size_t>(res) * res);
  for (size_t i = 0; i < static_cast<size_t>(res); ++i)
    for (size_t j = 0; j < static_cast<size_t>(res); ++j)
      w[i * res + j] =
          f[i * n + j] - f[(i + 1) * n + j] - f[i * n + j + 1] + f[(i + 1) * n + j + 1];
  return w;
}

double latlong_texel_solid_angle(int row, int width, int height) {
  PRT_ASSERT(width > 0 && height > 0 && row >= 0 && row < height,
             "latlong_texel_solid_angle: row outside the map");
  // cos θ_j − cos θ_{j+1} = 2 sin(θ_mid) sin(Δθ/2): no cancellation at the poles.
  const double dtheta = std::numbers::pi / height;
  const double theta_mid = (row + 0.5) * dtheta;
  return (2.0 * std::numbers::pi / width) * 2.0 * std::sin(theta_mid) * std::sin(0.5 * dtheta);
}

std::vector<double> latlong_row_weights(int width, int height) {
  std::vector<double> w(static_cast<size_t>(height));
  for (int j = 0; j < height; ++j)
    w[static_cast<size_t>(j)] = latlong_texel_solid_angle(j, width, height);
  return w;
}

}  // namespace prt
