// prtlab/envmap/exr_io.h — environment maps from and to OpenEXR files, validated.
//
// Layouts read (the pixels come through image/exr_image.h: half or float channels, RGB, RGBA
// or Y, any data window):
//   * lat-long: one W×H image, the convention of envmap.h.
//   * six face files, in the order +X, −X, +Y, −Y, +Z, −Z, each square, all the same size,
//     each stored as the face itself (row 0 = t = 0, cube_faces.h).
//   * a cross, one image of F-sized squares, detected by its aspect ratio:
//
//       horizontal 4F × 3F                 vertical 3F × 4F
//           .   +Y   .    .                    .   +Y   .
//          −X   +Z   +X   −Z                  −X   +Z   +X
//           .   −Y   .    .                    .   −Y   .
//                                               .   −Z*  .
//
//     Every face sits unrotated (its row 0 at the top of its square, s to the right) — the
//     unfolding of cube_faces.h, whose edges meet — except −Z* in the vertical cross, which is
//     rotated by 180° (its row 0 at the bottom, s to the left) so that its t = 1 edge (y = −1)
//     meets −Y's bottom edge (z = −1): the usual arrangement of vertical crosses.
//     The unused squares are ignored (neither read nor validated).
//
// Validation (every texel of what is used):
//   * NaN and ±Inf are bad, and so is a finite channel beyond kMaxTexelMagnitude = 1e15
//     (core/limits.h: the projection and render sums of such texels would overflow float;
//     a texel of 3.4e38 rendered 1098 NaN values out of 3072 before this rule).
//   * Negative values: lossy EXR compression (DWAA/DWAB) leaves small negatives
//     around dark texels — Blender's CC0 studio lights (`make envmaps`) have values down to
//     −3.9e-3 with mean radiance 0.2–1.1 (measured: 3 to 5053 such texels per 1024×512
//     file). Rule: with τ = 1e-2 · max(1, mean luminance) (Rec. 709 luminance, mean over the
//     finite texels of the file), a texel whose most negative channel is ≥ −τ is taken as
//     compression noise: its negative channels are set to 0 silently and counted in
//     EnvMap::cleanup(). A channel below −τ is bad data (a signed test image, a broken
//     conversion): 1% of the map's mean or of unit radiance is far above codec noise and far
//     below anything physical. Scaling by max(1, ·) keeps very dark maps from rejecting noise
//     whose size does not shrink with their exposure. Noise needs a map to sit on: a file with
//     no positive texel and negatives within −τ is an InputError ("no texel is positive"),
//     not a black map.
//   * Bad texels → InputError(file, "pixels", "3 NaN, 1 Inf, 12 negative texels (min -2.5)"),
//     counted per texel (a texel counts once: NaN before Inf before too large before
//     negative), unless
//     clamp_invalid: then every bad texel becomes (0, 0, 0), one warning with the same counts
//     goes to stderr, and the count is in EnvMap::cleanup().invalid_clamped.
// Missing files, non-EXR files, truncated files and missing channels → InputError naming the
// file and the field (image/exr_image.h).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "envmap/envmap.h"

namespace prt {

struct EnvLoadOptions {
  bool clamp_invalid = false;  ///< zero bad texels with one warning instead of failing
};

enum class CrossLayout { Horizontal, Vertical };

/// A lat-long map from one EXR file.
EnvMap load_latlong_exr(const std::string& path, const EnvLoadOptions& opts = {});
/// A cubemap from six EXR files in face order +X, −X, +Y, −Y, +Z, −Z.
EnvMap load_cubemap_faces_exr(const std::vector<std::string>& paths,
                              const EnvLoadOptions& opts = {});
/// A cubemap from one cross image (horizontal or vertical, by aspect ratio; see above).
EnvMap load_cubemap_cross_exr(const std::string& path, const EnvLoadOptions& opts = {});

/// Dispatch on layout_hint: "latlong", "cubemap-cross", or "auto" / "" (4:3 or 3:4 → cross,
/// anything else → lat-long). Unknown hints → InputError(path, "layout", …).
EnvMap load_envmap(const std::string& path, const std::string& layout_hint = "auto",
                   const EnvLoadOptions& opts = {});

/// Writers: float RGB, lossless (ZIP), atomic. The map must have the matching layout.
void write_latlong_exr(const std::string& path, const EnvMap& latlong);
void write_cubemap_faces_exr(const std::array<std::string, 6>& paths, const EnvMap& cubemap);
void write_cubemap_cross_exr(const std::string& path, const EnvMap& cubemap,
                             CrossLayout layout = CrossLayout::Horizontal);

/// The validation rule above, on width*height RGB texels in place (exposed for tests and for
/// other loaders). Throws InputError(file, "pixels", …) or, with clamp_invalid, warns; returns
/// what was replaced. `allow_negative` skips the negative check (signed test maps only).
TexelCleanup validate_radiance(const std::string& file, std::vector<float>& rgb,
                               const EnvLoadOptions& opts, bool allow_negative = false);

}  // namespace prt
