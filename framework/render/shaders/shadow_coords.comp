#version 450
// shadow_coords.comp — per vertex, light pc.light's shadow lookup (prt_shadow.glsl's
// prt_shadow_vertex: map coordinates, the reference depth and the PCSS kernel radius from a
// blocker search), run once after the light's map was drawn (render/shadow_pass.h) instead of in
// every frame's vertex shader. Out: vec4 [V][4], slot pc.light; the mesh pass reads it as vertex
// attributes.
#define PRT_SHADOW_COMPUTE 1
layout(local_size_x = 64) in;

#include "prt_shadow.glsl"

layout(std430, set = 0, binding = 10) readonly buffer PrtPositions { float prt_position_data[]; };
layout(std430, set = 0, binding = 11) readonly buffer PrtNormals { float prt_normal_data[]; };
layout(std430, set = 0, binding = 12) writeonly buffer PrtShadowCoords { vec4 prt_shadow_coords[]; };
layout(push_constant) uniform ShadowCoordsPush {
  uint vertices;
  uint light;  // 0..3
} pc;

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= pc.vertices) return;
  vec3 p = vec3(prt_position_data[3u * v], prt_position_data[3u * v + 1u], prt_position_data[3u * v + 2u]);
  vec3 n = vec3(prt_normal_data[3u * v], prt_normal_data[3u * v + 1u], prt_normal_data[3u * v + 2u]);
  prt_shadow_coords[4u * v + pc.light] = prt_shadow_vertex(int(pc.light), p, normalize(n));
}
