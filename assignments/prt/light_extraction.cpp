// light_extraction.cpp — Part 7 (bonus): cut the brightest compact light out of the environment.
//
// What it is for: the hybrid of docs/hybrid.md shadow-maps the brightest compact lights and
// leaves the low-frequency rest to PRT. Your function finds one light in the map — where it is,
// how large its cone is, how much power it carries — and writes the map without it, the residual
// that PRT projects. The framework (lights/light_extraction.h) calls it once per light on the
// map so far and decides which lights to keep (prtlab extract-lights; precompute's "lights"
// stage → lights.npy, light_residual.npy). The hybrid is only as good as this split: whatever
// energy leaves the map must arrive in a light, or the picture gets darker.
// What you may change: the body of extract_light (keep the signature: transfer/lesson.h
// declares it); you may add helpers in this file.
// Handout: docs/handout.md#part-7
//
// Student copy, generated from reference/prt/light_extraction.cpp by tools/make_assignments.py.
// Edit it: replace the 1 TODO below with your code.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "core/todo.h"
#include "envmap/envmap.h"
#include "transfer/lesson.h"

namespace prt::parts {

// Texels t of env: direction ω_t, solid angle ΔΩ_t, radiance L_t (env.texel(t)); Y = rgb_luminance.
//   peak    p = argmax_t Y(L_t) over the texels with search.skip[t] == 0
//   cones   α_t = angle(ω_t, ω_p); cone(θ) = { α ≤ θ }, ring(θ) = { θ < α ≤ 1.5θ } (kFillRingOuter)
//   fill    F(θ) = Σ_ring L ΔΩ / Σ_ring ΔΩ                          (ConeTexels::fill)
//   excess  X(θ) = Σ_{cone θ} (Y(L_t) − Y(F(θ))) ΔΩ_t
//   grow    θ_0 = 2√ΔΩ_p, θ ← kConeGrowth·θ while θ ≤ search.max_radius; the light's cone is the
//           first θ with X(θ) > 0 and |X(kConeGrowth·θ) − X(θ)| ≤ kPlateau·X(θ) (none: not compact)
//   power   F = max(0, F(θ)) rounded to float;  E_c = Σ_{cone θ} (L_c − F_c) ΔΩ
//   where   e_t = max(0, Y(L_t − F)) ΔΩ_t;  direction = normalize(Σ e_t ω_t)
//   size    angular_radius = √(2 Σ e_t β_t² / Σ e_t), β_t = angle(ω_t, direction)
//   cut     residual_t = F for t in the cone; every other texel keeps L_t
// so that Σ_t residual_t ΔΩ_t + E = Σ_t L_t ΔΩ_t: what leaves the map is exactly the light.
// Accumulate in double; angle_between (stable at 0) for angles.
void extract_light(const EnvMap& env, const LightSearch& search, float* residual,
                   FoundLight* light) {
  PRT_TODO("extract_light", "docs/handout.md#part-7");
  // 1. peak: one pass over the texels for the brightest one not skipped; store its index.
  // 2. grow: collect the texels around the peak once (a ConeTexels out to
  // kFillRingOuter·kConeGrowth·max_radius, which fill(θ) needs); for each θ compute
  // X(θ) and X(kConeGrowth·θ) over the first count_within(θ) texels and stop at the plateau.
  // No plateau before max_radius: leave cone_radius at 0 and return.
  // 3. measure against the float fill: the residual stores F as float, so the power must
  // be Σ (L − F) ΔΩ with that rounded F, or energy is off by the rounding.
  // 4. cut: every cone texel of the residual becomes F; nothing else changes.
}

}  // namespace prt::parts
