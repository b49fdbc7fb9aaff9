#version 450
// prt_mesh_lights.vert — the mesh pass's Lights variant: no PRT (radiance 0), only the surface
// prt_mesh_hybrid.frag shades the shadow-mapped lights at. Reads no lesson file.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 0) out vec3 out_radiance;

#include "prt_mesh_common.glsl"
#include "prt_mesh_surface.glsl"

void main() {
  gl_Position = pc.view_proj * vec4(in_position, 1.0);
#ifdef PRT_SHADOW_LIT
  out_radiance = prt_lit_radiance();
#else
  out_radiance = vec3(0.0);
  prt_pass_surface();
#endif
}
