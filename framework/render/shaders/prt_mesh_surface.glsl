// prt_mesh_surface.glsl — what the Hybrid and Lights vertex shaders pass to prt_mesh_hybrid.frag
// beside the Gouraud radiance: the world position, the normal and the albedo ρ (set 1, binding 5:
// one float per vertex), interpolated per fragment for the lights' per-pixel shading.
layout(location = 1) out vec3 out_world;
layout(location = 2) out vec3 out_normal;
layout(location = 3) out float out_albedo;
layout(std430, set = 1, binding = 5) readonly buffer PrtAlbedo { float prt_albedo_data[]; };

void prt_pass_surface() {
  out_world = in_position;
  out_normal = in_normal;
  out_albedo = prt_albedo_data[gl_VertexIndex];
}
