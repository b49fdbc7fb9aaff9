// prtlab/lights/light_extraction.h — the brightest compact lights of an HDR envmap, cut out as
// directional lights, and the residual map that PRT keeps (the hybrid of docs/hybrid.md).
//
// The lecture's "industrial solution" to environment shadows: shadow-map the one (or few)
// brightest lights, and leave the low-frequency rest to PRT. This module does the split:
//
//     L(ω) = L_res(ω) + Σ_j E_j δ(ω − ω_j)      (in the integral sense, per RGB channel)
//
// where each light j is a small cone of texels around a bright peak, E_j = ∫_cone (L − fill) dω is
// its power (radiance · sr: the irradiance it gives a surface facing it), and L_res is the map with
// the cone's texels replaced by the fill. So Σ_texels L_res ΔΩ + Σ_j E_j = Σ_texels L ΔΩ exactly
// (up to double rounding: the powers are computed from the float texels actually stored).
//
// Method (one light at a time, on the residual so far). Steps 1-3 are the lesson's Part 7
// (parts::extract_light, transfer/lesson.h; the reference: reference/prt/light_extraction.cpp),
// this module runs it and does step 4:
//   1. peak: the brightest texel (Rec. 709 luminance) not inside an already examined cone; none
//      left brighter than kPeakOverMean × the map's mean luminance → stop ("nothing compact").
//   2. grow a cone about the peak, radius θ_n = θ_0 · 1.25ⁿ (θ_0 = two texel widths there), up to
//      max_radius_deg. At each θ the fill is the solid-angle-weighted mean RGB of the ring
//      (θ, 1.5θ] just outside (ConeTexels::fill, lights/cone_texels.h), and the excess
//      X(θ) = Σ_{cone θ} (Y − Y_fill) ΔΩ. The light's cone is the first θ where widening by 25%
//      changes X by less than 2%: the light has ended and the ring is sky. No such θ before the
//      cap → not compact (a broad window, an overcast sky).
//   3. the light: direction = the excess-weighted centroid of the cone's texels (positive excess
//      only); angular_radius = √(2⟨θ²⟩) of that excess about the direction (a uniform disc of
//      radius r gives r); power = Σ (L − fill) ΔΩ per channel; the residual's cone holds the fill.
//      This module adds solid_angle = 2π(1 − cos angular_radius), the cone's solid angle and
//      energy_fraction = the power's luminance / the map's luminous energy, and checks what the
//      lesson returned (NaN/Inf, a direction that is not unit, a cone past the cap, a peak
//      outside the map: NumericError naming extract_light). A lesson that returns no peak (a
//      stub) extracts no light: the note says so, and the hybrid is plain PRT.
//   4. accept (count = k: any compact light with positive power, until k; auto: energy_fraction ≥
//      threshold, at most kMaxLights) — then the lesson's residual is the map so far — or
//      remember the cone as examined and look at the next peak (at most kMaxExamined peaks).
// Lights are returned brightest (by luminous power) first.
//
// Failure cases (docs/hybrid.md shows them):
//   * Overcast or soft maps (courtyard.exr): no compact light carries the threshold → k = 0, the
//     hybrid is plain PRT. Correct, not a failure: there is no sharp shadow to keep.
//   * Two suns closer than about max_radius_deg: one cone holds both; the light sits at their
//     energy centroid with one shadow in between. Farther apart: two lights, two shadows.
//   * A light larger than max_radius_deg (a big softbox, a window) stays in the residual: its
//     shadow is soft, which PRT renders well.
//   * A coloured light on a sky of another hue: a channel of the power can be negative (the fill
//     is brighter than the light in that channel). It is kept: energy stays conserved.
//   * The fill is flat: the cone becomes one colour, the ring's mean. Harmless for PRT (the
//     residual is projected to a few SH bands), visible if the residual is looked at directly.
#pragma once

#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "envmap/envmap.h"
#include "transfer/lesson_table.h"

namespace prt {

inline constexpr int kMaxLights = 4;         ///< the most lights extract_lights returns
inline constexpr int kMaxExamined = 12;      ///< peaks looked at before giving up
inline constexpr double kPeakOverMean = 10;  ///< a peak dimmer than this × the mean is not a light

// rgb_luminance (Rec. 709: what texels and lights are ranked by) and angle_between are
// lights/cone_texels.h's, in the lesson API: Part 7 uses them too.

struct ExtractedLight {
  glm::dvec3 direction{0, 1, 0};  ///< unit, from the surface towards the light (envmap.h axes)
  glm::dvec3 power{0.0};          ///< E_j per RGB channel: ∫ (L − fill) dω over its cone
  double solid_angle = 0;         ///< sr: 2π(1 − cos angular_radius), the light's own size
  double angular_radius = 0;      ///< rad: √(2⟨θ²⟩) of its excess about direction
  double cone_radius = 0;         ///< rad: the cone replaced by the fill in the residual
  double cone_solid_angle = 0;    ///< sr: Σ ΔΩ of the texels replaced
  double energy_fraction = 0;     ///< luminance(power) / the map's luminous energy
  size_t peak_texel = 0;          ///< the texel the cone was grown about (EnvMap::texel index)
};

struct LightExtractionOptions {
  int count = -1;  ///< -1 = auto (by threshold); 0..kMaxLights = exactly that many if compact
  double threshold =
      0.05;  ///< auto: a light must carry ≥ this fraction of the map's luminous energy
  double max_radius_deg = 20;  ///< the largest cone that still counts as a compact light
};

struct LightExtraction {
  std::vector<ExtractedLight> lights;  ///< brightest first
  /// The candidates looked at and not kept, in order: too faint (below the threshold, or no
  /// positive power), or not compact (cone_radius 0, direction = the peak texel's).
  std::vector<ExtractedLight> examined;
  EnvMap residual;        ///< same layout and size as the input
  double map_energy = 0;  ///< Σ Y ΔΩ of the input (luminance · sr)
  std::string note;       ///< why the search stopped, for meta.json and `info`
};

/// Splits env (method above), each light found and cut out by lesson.extract_light
/// (std::logic_error if the lesson lacks it). Preconditions: options.count in [-1, kMaxLights],
/// threshold in (0, 1], max_radius_deg in (0, 45] (PRT_ASSERT; the scene parser checks input).
LightExtraction extract_lights(const Lesson& lesson, const EnvMap& env,
                               const LightExtractionOptions& options = {});

/// Σ_j (ρ/π) E_j V_j max(0, n·ω_j): the lights' share of the hybrid's outgoing radiance at a
/// point with unit normal n and albedo ρ. visibility[j] ∈ [0, 1] (1 = light j unoccluded); an
/// empty vector means all visible. Directions are used as stored (rotate them first).
glm::dvec3 shade_lights(const std::vector<ExtractedLight>& lights, const glm::dvec3& n,
                        double albedo, const std::vector<double>& visibility = {});

/// The lights turned with the environment by R (directions R·ω_j; sizes and powers unchanged).
std::vector<ExtractedLight> rotate_lights(const std::vector<ExtractedLight>& lights,
                                          const glm::dmat3& R);

}  // namespace prt
