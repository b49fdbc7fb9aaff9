// prt_mesh_surface.glsl — what the Hybrid and Lights vertex shaders pass to prt_mesh_hybrid.frag
// beside the Gouraud radiance: per light j the unshadowed part of its shading at the vertex,
// ρ max(0, n·ω_j) (ρ: set 1, binding 5, one float per vertex; n the unit vertex normal), and its
// shadow lookup, computed per vertex when the map was drawn (shadow_coords.comp) and read here as
// attributes at PRT_SHADOW_LOCATION + j (render/mesh_pass.cpp). The fragment stage interpolates
// both and filters map j: only V_j is per pixel. Per vertex (Gouraud, as the PRT term is) because
// on lavapipe the normal's interpolation, renormalisation and dot per fragment, with ρ in a
// location of its own, cost ~0.05× of the PRT frame at 1280×720 on bunny_city (measured against
// per-fragment n·ω, alternating binaries), and because it lets the triangles that need no
// shadow-map taps shade all of it per vertex (below); analysis/hybrid_reference.cpp's
// light_pixels interpolates the same vertex terms over the hit triangle.
//
// PRT_SHADOW_LIT (the "lit" pipelines, render/shadow_pass.h "Triangles without taps"): for the
// triangles where every light is either fully unoccluded over the whole PCF footprint (V_j = 1)
// or below every vertex's horizon (the term is 0), the lights' whole share is per vertex:
// prt_lit_radiance() = Σ_j (E_j/π) ρ max(0, n·ω_j), added to the Gouraud radiance, and the
// fragment stage is prt_mesh.frag's — the same image as the taps with V_j = 1, at PRT's cost.
#include "prt_shadow.glsl"

layout(std430, set = 1, binding = 5) readonly buffer PrtAlbedo { float prt_albedo_data[]; };

#ifdef PRT_SHADOW_LIT
vec3 prt_lit_radiance() {
  vec3 sum = vec3(0.0);
  vec3 n = normalize(in_normal);
  float rho = prt_albedo_data[gl_VertexIndex];
  for (int j = 0; j < PRT_SHADOW_LIGHTS; ++j)
    sum += prt_lights[j].irradiance.rgb * (rho * max(dot(n, prt_lights[j].direction.xyz), 0.0));
  return sum * (1.0 / kPi);
}
#else
layout(location = 1) out vec4 out_lit;  // component j: ρ max(0, n·ω_j) at the vertex
layout(location = 2) out vec4 out_shadow[PRT_SHADOW_SLOTS];
#if PRT_SHADOW_LIGHTS > 0
layout(location = PRT_SHADOW_LOCATION) in vec4 in_shadow_coord[PRT_SHADOW_LIGHTS];
#endif

void prt_pass_surface() {
  out_lit = vec4(0.0);
#if PRT_SHADOW_LIGHTS > 0
  vec3 n = normalize(in_normal);
  float rho = prt_albedo_data[gl_VertexIndex];
  for (int j = 0; j < PRT_SHADOW_LIGHTS; ++j) {
    out_lit[j] = rho * max(dot(n, prt_lights[j].direction.xyz), 0.0);
    out_shadow[j] = in_shadow_coord[j];
  }
#else
  out_shadow[0] = vec4(0.0);
#endif
}
#endif
