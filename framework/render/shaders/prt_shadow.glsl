// prt_shadow.glsl — the hybrid's lights with shadow-mapped visibility (render/shadow_pass.h):
// set 1 of the mesh pass's Hybrid and Lights variants. A compute pass finds each light's
// shadow-map coordinates and penumbra per vertex when the map was drawn (prt_shadow_vertex, the
// blocker search of PCSS, in shadow_coords.comp), which the vertex stage reads as attributes;
// the fragment stage filters (prt_shadow_pcf) and shades
//   Σ_j (ρ/π) E_j V_j max(0, n·ω_j)
// as analysis/hybrid_reference.h's light_pixels does on the CPU with shadow rays.
// The C++ mirror of PrtLights is LightsBlock in framework/render/shadow_pass.cpp.
// PRT_SHADOW_LIGHTS = k (0..4, set by the framework; the pipeline is rebuilt when k changes):
// the loops over the lights are unrolled and a light's map is a constant binding. On lavapipe a
// branch skips no work (both sides run, masked), so only a light not compiled in is free.

#ifndef PRT_SHADOW_LIGHTS
#define PRT_SHADOW_LIGHTS 0
#endif
#define PRT_SHADOW_SLOTS (PRT_SHADOW_LIGHTS > 0 ? PRT_SHADOW_LIGHTS : 1)

struct PrtShadowLight {
  mat4 clip_from_world;  // world → shadow clip: x, y in [-1, 1], depth 0 (nearest the light) .. 1
  vec4 direction;        // xyz: unit, towards the light; w: tan θ, θ = acos(1 − Ω/2π)
  vec4 irradiance;       // rgb: E_j, the irradiance at normal incidence (lights.npy's power)
  vec4 extent;           // x: the map's side, y: its depth range, z: one texel (world units)
};
// PRT_SHADOW_COMPUTE (shadow_coords.comp): the same bindings in the compute pass's set 0, and only
// what prt_shadow_vertex needs.
#ifdef PRT_SHADOW_COMPUTE
#define PRT_SHADOW_SET 0
#else
#define PRT_SHADOW_SET 1
#endif
layout(std140, set = PRT_SHADOW_SET, binding = 0) uniform PrtLights {
  PrtShadowLight prt_lights[4];
  uvec4 prt_light_count;  // x: lights in the block (the renderer compiles PRT_SHADOW_LIGHTS ≤ x)
};
#ifndef PRT_SHADOW_COMPUTE
// Depth-compare samplers (LESS_OR_EQUAL, bilinear where the device filters D32): one texture()
// is a 2×2 PCF of "reference ≤ stored".
layout(set = 1, binding = 1) uniform sampler2DShadow prt_shadow_map0;
layout(set = 1, binding = 2) uniform sampler2DShadow prt_shadow_map1;
layout(set = 1, binding = 3) uniform sampler2DShadow prt_shadow_map2;
layout(set = 1, binding = 4) uniform sampler2DShadow prt_shadow_map3;
#else
// Bindings 6–9: the same maps, raw depth, for the blocker search.
layout(set = PRT_SHADOW_SET, binding = 6) uniform sampler2D prt_shadow_depth0;
layout(set = PRT_SHADOW_SET, binding = 7) uniform sampler2D prt_shadow_depth1;
layout(set = PRT_SHADOW_SET, binding = 8) uniform sampler2D prt_shadow_depth2;
layout(set = PRT_SHADOW_SET, binding = 9) uniform sampler2D prt_shadow_depth3;
#endif

const int kSearchTaps = 8;  // shadow_pass.h kShadowSearchTaps (the compute pass)
const int kPcfTaps = 6;     // shadow_pass.h kShadowPcfTaps (fragment stage)
const float kPi = 3.14159265358979;

#ifndef PRT_SHADOW_COMPUTE
/// Bilinear compare tap of map j (j is a constant after unrolling: the branches fold).
float prt_shadow_tap(int j, vec3 uv_ref) {
  if (j == 0) return texture(prt_shadow_map0, uv_ref);
  if (j == 1) return texture(prt_shadow_map1, uv_ref);
  if (j == 2) return texture(prt_shadow_map2, uv_ref);
  return texture(prt_shadow_map3, uv_ref);
}
#else
/// The raw 2×2 depths about uv in map j.
vec4 prt_shadow_gather(int j, vec2 uv) {
  if (j == 0) return textureGather(prt_shadow_depth0, uv, 0);
  if (j == 1) return textureGather(prt_shadow_depth1, uv, 0);
  if (j == 2) return textureGather(prt_shadow_depth2, uv, 0);
  return textureGather(prt_shadow_depth3, uv, 0);
}
#endif

/// Point s of n on the unit disc: radius √((s+½)/n), golden-angle azimuth (equal areas, no rings;
/// the spiral of hybrid_reference.cpp's disc_directions).
vec2 prt_disc_tap(int s, int n) {
  float r = sqrt((float(s) + 0.5) / float(n));
  float a = float(s) * 2.39996323;
  return r * vec2(cos(a), sin(a));
}

#ifdef PRT_SHADOW_COMPUTE
/// Per vertex (shadow_coords.comp), light j at world point p with unit normal n: (uv, reference depth, kernel radius
/// in uv) for prt_shadow_pcf. The receiver moves 1.5 texels along n (normal offset); the blocker
/// search averages the depths in front of it over a disc of radius tan θ · d_r (the widest
/// penumbra possible), clamped to [1, 32] texels; the kernel is the penumbra tan θ (d_r − d_b)
/// (≥ ½ texel), and the reference depth carries the receiver-plane bias for it.
vec4 prt_shadow_vertex(int j, vec3 p, vec3 n) {
  PrtShadowLight L = prt_lights[j];
  float texel = L.extent.z, range = L.extent.y, side = L.extent.x, tan_t = L.direction.w;
  float ndl = dot(n, L.direction.xyz);
  vec4 c = L.clip_from_world * vec4(p + n * (1.5 * texel), 1.0);
  vec2 uv = c.xy * 0.5 + 0.5;
  float d = c.z;
  // The receiver's own depth changes by slope × distance across a kernel (acne within PCF).
  float slope = min(sqrt(max(1.0 - ndl * ndl, 0.0)) / max(abs(ndl), 1e-3), 8.0);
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
  float w = 0.5 * texel;
  if (blockers > 0.0) w = clamp(tan_t * (d - depth_sum / blockers) * range, 0.5 * texel, search);
  float ref = d - (texel + (w + texel) * slope) / range;
  return vec4(uv, ref, w / side);
}
#endif

#ifndef PRT_SHADOW_COMPUTE
/// Fragment stage: V_j from prt_shadow_vertex's interpolated s: the mean of kPcfTaps bilinear
/// compare taps on the spiral over the kernel's disc.
float prt_shadow_pcf(int j, vec4 s) {
  float v = 0.0;
  for (int t = 0; t < kPcfTaps; ++t) {
    vec2 o = s.w * prt_disc_tap(t, kPcfTaps);
    v += prt_shadow_tap(j, vec3(s.xy + o, s.z));
  }
  return v / float(kPcfTaps);
}
#endif
