#version 450
// prt_mesh_hybrid.frag — the Hybrid and Lights variants' fragments: the interpolated per-vertex
// radiance plus the lights shaded per fragment with their shadow maps (prt_shadow.glsl), times
// pc.scale: Σ_j (E_j/π) V_j ⟨ρ max(0, n·ω_j)⟩, the bracket interpolated from the vertices
// (prt_mesh_surface.glsl says why) and V_j filtered from map j per fragment.
layout(location = 0) in vec3 in_radiance;
layout(location = 0) out vec4 out_color;

#include "prt_mesh_common.glsl"
#include "prt_shadow.glsl"

layout(location = 1) in vec4 in_lit;  // component j: ρ max(0, n·ω_j), interpolated
layout(location = 2) in vec4 in_shadow[PRT_SHADOW_SLOTS];

void main() {
  vec3 sum = vec3(0.0);
  for (int j = 0; j < PRT_SHADOW_LIGHTS; ++j)
    sum += prt_lights[j].irradiance.rgb * (prt_shadow_pcf(j, in_shadow[j]) * in_lit[j]);
  out_color = vec4((in_radiance + sum * (1.0 / kPi)) * pc.scale, 1.0);
}
