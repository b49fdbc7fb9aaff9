// prt_mesh_surface.glsl — what the Hybrid and Lights vertex shaders pass to prt_mesh_hybrid.frag
// beside the Gouraud radiance: the normal, the albedo ρ (set 1, binding 5: one float per vertex)
// and each light's shadow lookup (prt_shadow.glsl's prt_shadow_vertex), interpolated per fragment
// for the lights' per-pixel shading.
#include "prt_shadow.glsl"

layout(location = 1) out vec4 out_normal_albedo;  // xyz: the vertex normal, w: ρ
layout(location = 2) out vec4 out_shadow[PRT_SHADOW_SLOTS];
layout(std430, set = 1, binding = 5) readonly buffer PrtAlbedo { float prt_albedo_data[]; };

void prt_pass_surface() {
  out_normal_albedo = vec4(in_normal, prt_albedo_data[gl_VertexIndex]);
  vec3 n = normalize(in_normal);
  for (int j = 0; j < PRT_SHADOW_LIGHTS; ++j) out_shadow[j] = prt_shadow_vertex(j, in_position, n);
#if PRT_SHADOW_LIGHTS == 0
  out_shadow[0] = vec4(0.0);
#endif
}
