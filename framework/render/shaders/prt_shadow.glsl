// prt_shadow.glsl — the hybrid's lights with shadow-mapped visibility (render/shadow_pass.h):
// set 1 of the mesh pass's Hybrid and Lights variants, and the shading
//   Σ_j (ρ/π) E_j V_j max(0, n·ω_j)
// that analysis/hybrid_reference.h's light_pixels computes on the CPU with shadow rays.
// The C++ mirror of PrtLights is LightsBlock in framework/render/shadow_pass.cpp.

struct PrtShadowLight {
  mat4 clip_from_world;  // world → shadow clip: x, y in [-1, 1], depth 0 (nearest the light) .. 1
  vec4 direction;        // xyz: unit, towards the light; w: tan θ, θ = acos(1 − Ω/2π)
  vec4 irradiance;       // rgb: E_j, the irradiance at normal incidence (lights.npy's power)
  vec4 extent;           // x: the map's side, y: its depth range, z: one texel (world units)
};
layout(std140, set = 1, binding = 0) uniform PrtLights {
  PrtShadowLight prt_lights[4];
  uvec4 prt_light_count;  // x: lights in use (0..4)
};
layout(set = 1, binding = 1) uniform sampler2D prt_shadow_map0;
layout(set = 1, binding = 2) uniform sampler2D prt_shadow_map1;
layout(set = 1, binding = 3) uniform sampler2D prt_shadow_map2;
layout(set = 1, binding = 4) uniform sampler2D prt_shadow_map3;

const int kSearchTaps = 8;  // shadow_pass.h kShadowSearchTaps
const int kPcfTaps = 16;    // shadow_pass.h kShadowPcfTaps
const float kPi = 3.14159265358979;

/// The 2×2 depths about uv in map j (j is uniform: the branches are too).
vec4 prt_shadow_gather(uint j, vec2 uv) {
  if (j == 0u) return textureGather(prt_shadow_map0, uv, 0);
  if (j == 1u) return textureGather(prt_shadow_map1, uv, 0);
  if (j == 2u) return textureGather(prt_shadow_map2, uv, 0);
  return textureGather(prt_shadow_map3, uv, 0);
}

/// Point s of n on the unit disc: radius √((s+½)/n), golden-angle azimuth (equal areas, no rings;
/// the spiral of hybrid_reference.cpp's disc_directions).
vec2 prt_disc_tap(int s, int n) {
  float r = sqrt((float(s) + 0.5) / float(n));
  float a = float(s) * 2.39996323;
  return r * vec2(cos(a), sin(a));
}

/// V_j ∈ [0, 1] at world point p with unit normal n facing the light (ndl = n·ω_j > 0):
/// blocker search, then PCF with the penumbra tan θ · (d_r − d_b) (shadow_pass.h).
float prt_shadow_visibility(uint j, vec3 p, vec3 n, float ndl) {
  PrtShadowLight L = prt_lights[j];
  float texel = L.extent.z, range = L.extent.y, side = L.extent.x, tan_t = L.direction.w;
  vec4 c = L.clip_from_world * vec4(p + n * (1.5 * texel), 1.0);  // normal offset
  vec2 uv = c.xy * 0.5 + 0.5;
  float d = c.z;
  // Receiver-plane bias: the receiver's own depth changes by slope × distance across the kernel.
  float slope = min(sqrt(max(1.0 - ndl * ndl, 0.0)) / max(ndl, 1e-3), 8.0);
  float search = clamp(tan_t * d * range, texel, 32.0 * texel);  // world units
  float blockers = 0.0, depth_sum = 0.0;
  for (int s = 0; s < kSearchTaps; ++s) {
    vec2 o = prt_disc_tap(s, kSearchTaps) * search;
    vec4 g = prt_shadow_gather(j, uv + o / side);
    float front = d - (texel + (length(o) + texel) * slope) / range;
    for (int i = 0; i < 4; ++i)
      if (g[i] < front) {
        blockers += 1.0;
        depth_sum += g[i];
      }
  }
  if (blockers == 0.0) return 1.0;
  float w = clamp(tan_t * (d - depth_sum / blockers) * range, texel, search);
  float lit = 0.0;
  for (int s = 0; s < kPcfTaps; ++s) {
    vec2 o = prt_disc_tap(s, kPcfTaps) * w;
    vec4 g = prt_shadow_gather(j, uv + o / side);
    float front = d - (texel + (length(o) + texel) * slope) / range;
    for (int i = 0; i < 4; ++i) lit += g[i] < front ? 0.0 : 1.0;
  }
  return lit / float(4 * kPcfTaps);
}

/// Σ_j (ρ/π) E_j V_j max(0, n·ω_j) at world point p, unit normal n, albedo ρ.
vec3 prt_shade_lights(vec3 p, vec3 n, float albedo) {
  vec3 sum = vec3(0.0);
  for (uint j = 0u; j < prt_light_count.x; ++j) {
    float ndl = dot(n, prt_lights[j].direction.xyz);
    if (ndl <= 0.0) continue;
    sum += prt_lights[j].irradiance.rgb * (prt_shadow_visibility(j, p, n, ndl) * ndl);
  }
  return sum * (albedo / kPi);
}
