#version 450
// prt_mesh.frag — writes the interpolated per-vertex radiance (Gouraud), times pc.scale.
layout(location = 0) in vec3 in_radiance;
layout(location = 0) out vec4 out_color;

#include "prt_mesh_common.glsl"

void main() { out_color = vec4(in_radiance * pc.scale, 1.0); }
