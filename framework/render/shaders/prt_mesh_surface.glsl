// prt_mesh_surface.glsl — what the Hybrid and Lights vertex shaders pass to prt_mesh_hybrid.frag
// beside the Gouraud radiance: the normal, the albedo ρ (set 1, binding 5: one float per vertex)
// and each light's shadow lookup, computed per vertex when its map was drawn (shadow_coords.comp)
// and read here as attributes at PRT_SHADOW_LOCATION + j (render/mesh_pass.cpp), interpolated per
// fragment for the lights' per-pixel shading.
#include "prt_shadow.glsl"

layout(location = 1) out vec4 out_normal_albedo;  // xyz: the vertex normal, w: ρ
layout(location = 2) out vec4 out_shadow[PRT_SHADOW_SLOTS];
layout(std430, set = 1, binding = 5) readonly buffer PrtAlbedo { float prt_albedo_data[]; };
#if PRT_SHADOW_LIGHTS > 0
layout(location = PRT_SHADOW_LOCATION) in vec4 in_shadow_coord[PRT_SHADOW_LIGHTS];
#endif

void prt_pass_surface() {
  out_normal_albedo = vec4(in_normal, prt_albedo_data[gl_VertexIndex]);
#if PRT_SHADOW_LIGHTS > 0
  for (int j = 0; j < PRT_SHADOW_LIGHTS; ++j) out_shadow[j] = in_shadow_coord[j];
#else
  out_shadow[0] = vec4(0.0);
#endif
}
