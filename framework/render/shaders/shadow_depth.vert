#version 450
// shadow_depth.vert — one light's shadow map (render/shadow_pass.h): the mesh's positions
// projected along the light, depth only (no fragment shader; the rasterizer's slope-scaled bias
// is set by the pipeline).
layout(location = 0) in vec3 in_position;
layout(push_constant) uniform ShadowPush {
  mat4 clip_from_world;  // ShadowFrame::clip_from_world: x, y in [-1, 1], depth in [0, 1]
} pc;

void main() { gl_Position = pc.clip_from_world * vec4(in_position, 1.0); }
