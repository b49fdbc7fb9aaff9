// prtlab/envmap/envmap.h — HDR environment maps: the light L(ω) the lesson projects into SH.
//
// An EnvMap holds linear RGB radiance as a cubemap or a lat-long (equirectangular) image.
// Conventions (docs/conventions.md has the pictures; envmap/cube_faces.h the table):
//   * World axes: right-handed, +Y up (glTF). A direction d points *from* the shaded point
//     *towards* the light.
//   * Cubemap faces in the Vulkan/OpenGL order and orientation: index 0..5 = +X, −X, +Y, −Y,
//     +Z, −Z; each face stored row-major with row 0 at the top (t = 0) as the Vulkan spec's
//     cube-map face selection table defines (s, t) — the same bytes a VkImage cube layer holds.
//   * Lat-long: W×H, row 0 at the top (+Y). Column x covers φ ∈ [2πx/W, 2π(x+1)/W) with
//     φ = atan2(d.x, −d.z) + π, and φ = 2π wrapped to 0; u = φ/2π. So u = 0 (and 1) looks
//     towards +Z, u = 0.25 towards −X, u = 0.5 down −Z, u = 0.75 towards +X: seen from the
//     centre facing −Z with +Y up, the image is not mirrored (+X is on the right).
//     Row y covers θ ∈ [πy/H, π(y+1)/H), θ = acos(d.y) measured from +Y; v = θ/π.
//     Inverse: d(θ, φ) = (−sin θ sin φ, cos θ, sin θ cos φ). Texel centres at
//     φ = 2π(x+0.5)/W, θ = π(y+0.5)/H.
//   * Texel weights are exact solid angles (envmap/texel_weights.h) and sum to 4π.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace prt {

enum class EnvLayout { Cubemap, LatLong };

/// One texel as the light projection sees it: its centre direction (unit), its exact solid
/// angle in steradians and its linear RGB radiance.
struct EnvTexel {
  glm::dvec3 dir;
  double solid_angle;
  glm::dvec3 radiance;
};

/// Texels a loader replaced by 0, counted per texel (a texel counts once per category).
struct TexelCleanup {
  size_t noise_clamped = 0;    ///< small negatives taken for compression noise (exr_io.h)
  double noise_min = 0.0;      ///< the most negative of those values
  size_t invalid_clamped = 0;  ///< NaN / Inf / large negative texels zeroed by clamp_invalid
};

class EnvMap {
 public:
  /// A cubemap of face_res² texels per face; faces[f] holds face_res*face_res*3 floats.
  static EnvMap cubemap(int face_res, std::array<std::vector<float>, 6> faces, std::string source);
  /// A lat-long map of width×height texels, width*height*3 floats.
  static EnvMap latlong(int width, int height, std::vector<float> rgb, std::string source);

  EnvLayout layout() const { return layout_; }
  int face_res() const { return face_res_; }             ///< cubemap only
  int width() const { return width_; }                   ///< lat-long: W; cubemap: face_res
  int height() const { return height_; }                 ///< lat-long: H; cubemap: face_res
  const std::string& source() const { return source_; }  ///< file or "procedural:<name>"

  /// Total texel count (6·res² or W·H) and the i-th texel; i in [0, texel_count()).
  /// Cubemap order: face-major, then row, then column. Lat-long: row, then column.
  size_t texel_count() const;
  EnvTexel texel(size_t i) const;

  /// Radiance seen in direction dir (unit), nearest texel. For the background and tests.
  glm::dvec3 lookup(const glm::dvec3& dir) const;
  /// Bilinear lookup (cubemap: within the face, clamped at the face edge).
  glm::dvec3 lookup_bilinear(const glm::dvec3& dir) const;

  /// Raw storage: cubemap face f (res*res*3) or the lat-long image (W*H*3).
  const std::vector<float>& face(int f) const { return faces_[static_cast<size_t>(f)]; }
  const std::vector<float>& pixels() const { return faces_[0]; }

  /// What the loader replaced by 0 (exr_io.h): compression noise and, with clamp_invalid, bad
  /// texels. All zero for maps made in code.
  const TexelCleanup& cleanup() const { return cleanup_; }
  void set_cleanup(const TexelCleanup& c) { cleanup_ = c; }

 private:
  EnvLayout layout_ = EnvLayout::LatLong;
  int face_res_ = 0, width_ = 0, height_ = 0;
  std::array<std::vector<float>, 6> faces_;
  std::vector<double> weights_;  ///< cached per-texel solid angles of one face / one column
  std::string source_;
  TexelCleanup cleanup_;
};

/// Lat-long coordinates (u, v) ∈ [0, 1)×[0, 1] of a unit direction (convention above).
void direction_to_latlong(const glm::dvec3& dir, double* u, double* v);
/// The unit direction at lat-long coordinates (u, v): θ = πv, φ = 2πu.
glm::dvec3 latlong_to_direction(double u, double v);

/// A summary for `prtlab info`: per-channel min / max / solid-angle-weighted mean radiance and
/// total power ∫ L dΩ (radiance · sr) per channel, computed in double over all texels.
struct EnvMapStats {
  EnvLayout layout = EnvLayout::LatLong;
  int width = 0, height = 0;  ///< lat-long W×H; cubemap face_res×face_res (×6 faces)
  size_t texels = 0;
  glm::dvec3 min{0.0}, max{0.0}, mean{0.0}, power{0.0};
  TexelCleanup cleanup;
};
EnvMapStats envmap_stats(const EnvMap& map);
/// Several lines of text: layout, resolution, source, the numbers above and the cleanup counts.
std::string format_envmap_stats(const EnvMapStats& stats, const std::string& source);

}  // namespace prt
