#version 450
// prt_mesh_hybrid.vert — the mesh pass's Hybrid variant (docs/hybrid.md): the Gouraud PRT of the
// residual light (the renderer binds light_residual.npy's SH, rotated, as the light) through the
// lesson's prt_shade_diffuse, plus the surface prt_mesh_hybrid.frag shades the lights at.
#include "prt_mesh_inputs.glsl"
#include "prt_diffuse.glsl"
#include "prt_mesh_surface.glsl"

void main() {
  gl_Position = pc.view_proj * vec4(in_position, 1.0);
  out_radiance = prt_shade_diffuse(uint(gl_VertexIndex), pc.coeffs);
#ifdef PRT_SHADOW_LIT
  out_radiance += prt_lit_radiance();
#else
  prt_pass_surface();
#endif
}
