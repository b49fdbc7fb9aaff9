// prtlab/envmap/texel_weights.h — exact solid angles of cubemap and lat-long texels.
//
// References
//   [Driscoll12]  R. Driscoll, "Cubemap Texel Solid Angle" (blog post, 2012) — the
//                 arctangent form below and the inclusion–exclusion over texel corners.
//
// Why exact weights (Σ L(ω_i) Y(ω_i) ΔΩ_i is the lesson's light projection):
//   * The uniform weight 4π/(6N²) ignores that corner texels subtend ~5.2x less than centre
//     texels: the projection is biased at every resolution.
//   * The popular approximation ΔΩ ≈ 4/(N²(1+u²+v²)^{3/2}) (the Jacobian at the texel centre)
//     overshoots: its sum exceeds 4π by 3.8e-3 (relative) at N = 8 and 6e-5 at N = 64.
//   * The exact formula evaluated in float *looks* right — its sum is 4π to < 1e-6 — but each
//     term is a difference of O(1) numbers that nearly cancel: the worst per-texel relative error
//     is 9e-3 at N = 256 and 0.24 at N = 1024 (measured). The tests compare every texel against a
//     high-accuracy numerical integral, not only the sum. Everything here is double.
//
// Face coordinates: x = 2s − 1, y = 2t − 1 ∈ [−1, 1] on the plane at distance 1 from the
// centre (cube_faces.h). The solid angle of the texel [x0, x1] × [y0, y1] is
//
//        y1 +-----------+          Ω = f(x0,y0) − f(x0,y1) − f(x1,y0) + f(x1,y1)
//           |           |
//           |   texel   |          f(x, y) = atan2(x·y, √(x² + y² + 1))
//           |           |                  = solid angle of the rectangle [0,x] × [0,y]
//        y0 +-----------+                    (signed), seen from the cube's centre
//           x0          x1
//
// by inclusion–exclusion of four rectangles anchored at the face centre (0, 0) [Driscoll12].
// f is the integral of dΩ = dx dy / (1 + x² + y²)^{3/2} over [0,x]×[0,y] (differentiate:
// ∂²f/∂x∂y is that integrand), which is what the tests integrate numerically.
// Rounding: each f is O(π/6) with error ≲ eps·π/6, so Ω has an absolute error ≲ 2.5e-16 sr:
// relative ≲ 3e-16·N² (1e-10 at N = 512, 5e-9 at N = 4096) — fine in double, fatal in float.
//
// Lat-long texels (envmap.h): row j covers θ ∈ [θ_j, θ_{j+1}], θ_j = πj/H, and 2π/W in φ, so
//     ΔΩ_j = (2π/W) (cos θ_j − cos θ_{j+1}) = (2π/W) · 2 sin((θ_j+θ_{j+1})/2) sin(π/(2H)).
// The product form (used here) has no cancellation near the poles; the difference form
// telescopes, so the weights sum to 4π exactly in exact arithmetic. Midpoint weights
// sin θ_c · (π/H)(2π/W) do *not* sum to 4π (they are 1 − O(1/H²) off).
#pragma once

#include <vector>

namespace prt {

/// f(x, y) = atan2(x·y, √(x²+y²+1)): solid angle of the face rectangle [0,x]×[0,y] (signed).
double face_rect_solid_angle(double x, double y);

/// Exact solid angle (sr) of the texel (row, col) of a res×res cube face. Depends only on the
/// position inside the face: all six faces share one table.
double cube_texel_solid_angle(int row, int col, int res);

/// All res² solid angles of one face, row-major (row 0 = t = 0). Their sum over 6 faces is 4π.
std::vector<double> cube_face_weights(int res);

/// Solid angle (sr) of any texel in row `row` of a W×H lat-long map.
double latlong_texel_solid_angle(int row, int width, int height);

/// The H per-row solid angles of a W×H lat-long map (every column alike): W·Σ = 4π.
std::vector<double> latlong_row_weights(int width, int height);

}  // namespace prt
