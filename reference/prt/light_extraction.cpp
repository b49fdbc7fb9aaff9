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
#include <algorithm>
#include <cmath>
#include <cstddef>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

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
  // BEGIN SOLUTION
  // HINT: 1. peak: one pass over the texels for the brightest one not skipped; store its index.
  // HINT: 2. grow: collect the texels around the peak once (a ConeTexels out to
  // HINT: kFillRingOuter·kConeGrowth·max_radius, which fill(θ) needs); for each θ compute
  // HINT: X(θ) and X(kConeGrowth·θ) over the first count_within(θ) texels and stop at the plateau.
  // HINT: No plateau before max_radius: leave cone_radius at 0 and return.
  // HINT: 3. measure against the float fill: the residual stores F as float, so the power must
  // HINT: be Σ (L − F) ΔΩ with that rounded F, or energy is off by the rounding.
  // HINT: 4. cut: every cone texel of the residual becomes F; nothing else changes.
  // HINT-CODE: const double reach = kFillRingOuter * kConeGrowth * search.max_radius;
  // HINT-CODE: const ConeTexels near(env, env.texel(peak).dir, reach);
  // HINT-CODE: const glm::vec3 fill_f(glm::max(fill, glm::dvec3(0.0)));
  // HINT-CODE: const glm::dvec3 F(fill_f);  // the fill as the residual stores it
  // HINT-CODE: light->power += (t.radiance - F) * t.solid_angle;
  // HINT-CODE: residual[3 * near.index(k) + c] = fill_f[c];
  const size_t n = env.texel_count();
  size_t peak = FoundLight::kNoTexel;
  double peak_y = -1;
  for (size_t i = 0; i < n; ++i) {
    if (search.skip[i]) continue;
    const double y = rgb_luminance(env.texel(i).radiance);
    if (y > peak_y) peak = i, peak_y = y;
  }
  if (peak == FoundLight::kNoTexel) return;
  light->peak = peak;
  const EnvTexel p = env.texel(peak);
  const double reach = kFillRingOuter * kConeGrowth * search.max_radius;
  const ConeTexels near(env, p.dir, reach);  // fill(θ) needs the ring of kConeGrowth·θ

  // X(θ) against the ring's fill; false where the ring is empty.
  const auto excess = [&](double theta, double* x) {
    glm::dvec3 fill(0.0);
    if (!near.fill(theta, &fill)) return false;
    const double fy = rgb_luminance(fill);
    double sum = 0;
    for (size_t k = 0, m = near.count_within(theta); k < m; ++k)
      sum += (rgb_luminance(near.texel(k).radiance) - fy) * near.texel(k).solid_angle;
    *x = sum;
    return true;
  };
  double theta = 2 * std::sqrt(p.solid_angle), found = 0;
  for (; theta <= search.max_radius; theta *= kConeGrowth) {
    double x0, x1;
    if (!excess(theta, &x0) || !excess(theta * kConeGrowth, &x1)) continue;
    if (x0 > 0 && std::abs(x1 - x0) <= kPlateau * x0) {
      found = theta;
      break;
    }
  }
  if (found == 0) return;  // not compact
  light->cone_radius = found;

  glm::dvec3 fill(0.0);
  near.fill(found, &fill);
  const glm::vec3 fill_f(glm::max(fill, glm::dvec3(0.0)));
  const glm::dvec3 F(fill_f);
  const size_t cone = near.count_within(found);
  glm::dvec3 centroid(0.0);
  for (size_t k = 0; k < cone; ++k) {
    const EnvTexel& t = near.texel(k);
    light->power += (t.radiance - F) * t.solid_angle;
    centroid += std::max(0.0, rgb_luminance(t.radiance - F)) * t.solid_angle * t.dir;
  }
  light->direction = glm::length(centroid) > 0 ? glm::normalize(centroid) : p.dir;
  double spread = 0, weight = 0;
  for (size_t k = 0; k < cone; ++k) {
    const EnvTexel& t = near.texel(k);
    const double e = std::max(0.0, rgb_luminance(t.radiance - F)) * t.solid_angle;
    const double b = angle_between(t.dir, light->direction);
    spread += e * b * b;
    weight += e;
  }
  light->angular_radius = weight > 0 ? std::sqrt(2 * spread / weight) : found;
  for (size_t k = 0; k < cone; ++k)
    for (int c = 0; c < 3; ++c) residual[3 * near.index(k) + c] = fill_f[c];
  // END SOLUTION
}

}  // namespace prt::parts
