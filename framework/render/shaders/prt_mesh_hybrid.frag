#version 450
// prt_mesh_hybrid.frag — the Hybrid and Lights variants' fragments: the interpolated per-vertex
// radiance plus the lights shaded per fragment with their shadow maps (prt_shadow.glsl), times
// pc.scale: Σ_j (ρ/π) E_j V_j max(0, n·ω_j), n the interpolated normal renormalised (as
// trace_camera's), ρ the interpolated albedo.
layout(location = 0) in vec3 in_radiance;
layout(location = 1) in vec4 in_normal_albedo;  // xyz: the normal, w: ρ
layout(location = 0) out vec4 out_color;

#include "prt_mesh_common.glsl"
#include "prt_shadow.glsl"

layout(location = 2) in vec4 in_shadow[PRT_SHADOW_SLOTS];

void main() {
  vec3 n = normalize(in_normal_albedo.xyz);
  vec3 sum = vec3(0.0);
  for (int j = 0; j < PRT_SHADOW_LIGHTS; ++j) {
    float ndl = max(dot(n, prt_lights[j].direction.xyz), 0.0);
    sum += prt_lights[j].irradiance.rgb * (prt_shadow_pcf(j, in_shadow[j]) * ndl);
  }
  out_color = vec4((in_radiance + sum * (in_normal_albedo.w / kPi)) * pc.scale, 1.0);
}
