// prtlab/sh/sh_window.h — per-band windows against ringing of truncated SH.
//
// A truncated SH series of a bright, compact light overshoots and goes negative away from it
// (Gibbs ringing: a delta light at order 2 reconstructs with a lobe of −0.20 of its peak, and
// the lobe does not vanish as the order grows). Scaling band l by a weight w_l ∈ [0, 1] that
// falls smoothly towards the cut trades sharpness for less ringing. Every window here keeps
// w_0 = 1, so the mean (band 0, total power) is untouched, and is zonal, so it commutes with
// rotation (apply it before or after ShRotation).
//
// References
//   [Sloan17] P.-P. Sloan, "Deringing Spherical Harmonics", SIGGRAPH Asia 2017 Technical Briefs —
//             Hann and Lanczos windows for SH, and choosing their width.
//   [Lanczos56] C. Lanczos, "Applied Analysis", 1956 — the σ factors (sinc window).
//   [pbrt-v2] M. Pharr, G. Humphreys, pbrt-v2 src/core/sh.cpp, SHReduceRinging — the regularised
//             weight 1/(1 + λ l²(l+1)²), which minimises the roughness ∫|ΔL|² plus λ-weighted
//             misfit (λ ≈ 0.005 in pbrt-v2).
#pragma once

#include <string>

namespace prt {

enum class ShWindow {
  None,         ///< w_l = 1
  Hann,         ///< w_l = (1 + cos(π l / h)) / 2 for l < h, else 0;  param h > 0 [Sloan17]
  Lanczos,      ///< w_l = sin(π l / h) / (π l / h) for 0 < l < h, w_0 = 1, else 0; h > 0
  Regularized,  ///< w_l = 1 / (1 + λ l² (l+1)²);  param λ ≥ 0 [pbrt-v2]
};

/// The usual parameter for an order-`order` series: h = order + 1 for Hann and Lanczos (so the
/// last kept band still has a nonzero weight), λ = 0.005 for Regularized, 0 for None.
double default_sh_window_param(ShWindow kind, int order);

/// w_l for one band. Throws InputError (field "sh_window") for a parameter out of range.
double sh_window_weight(ShWindow kind, int l, double param);

/// coeffs[k*channels + c] *= w_l for k < sh_count(order) (same parameter checks).
void apply_sh_window(double* coeffs, int order, ShWindow kind, double param, int channels = 1);

/// "none", "hann", "lanczos", "regularized" ↔ the enum; unknown names throw InputError
/// (field "sh_window", listing the accepted names).
ShWindow sh_window_from_name(const std::string& name);
const char* sh_window_name(ShWindow kind);

}  // namespace prt
