#version 450
// prt_mesh_hybrid.frag — the Hybrid and Lights variants' fragments: the interpolated per-vertex
// radiance plus the lights shaded per fragment with their shadow maps (prt_shadow.glsl), times
// pc.scale. The normal is the interpolated vertex normal, renormalised (as trace_camera's).
layout(location = 0) in vec3 in_radiance;
layout(location = 1) in vec3 in_world;
layout(location = 2) in vec3 in_normal;
layout(location = 3) in float in_albedo;
layout(location = 0) out vec4 out_color;

#include "prt_mesh_common.glsl"
#include "prt_shadow.glsl"

void main() {
  vec3 n = normalize(in_normal);
  out_color = vec4((in_radiance + prt_shade_lights(in_world, n, in_albedo)) * pc.scale, 1.0);
}
