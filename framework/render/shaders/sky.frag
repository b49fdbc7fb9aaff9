#version 450
// sky.frag — the environment seen along the view ray, rotated with the light.
//
// The environment turned by R shows L'(ω) = L(R⁻¹ω) (sh/sh_rotation.h's convention), so the
// cube is sampled at env_from_world · ω with env_from_world = R⁻¹ = Rᵀ. The cube's faces are the
// framework's envmap faces as stored (envmap/cube_faces.h: the Vulkan face order and (s, t)).
layout(location = 0) in vec2 in_ndc;
layout(location = 0) out vec4 out_color;
layout(set = 0, binding = 0) uniform samplerCube env;

layout(push_constant) uniform SkyPush {
  mat4 ray_from_ndc;    // inverse of (projection · view rotation): NDC → world direction
  vec4 env_from_world[3];  // columns of R⁻¹ (xyz), std430 mat3 padding made explicit
  float scale;          // 2^exposure in the viewer, 1 for headless renders
} pc;

void main() {
  vec4 p = pc.ray_from_ndc * vec4(in_ndc, 1.0, 1.0);
  vec3 world = normalize(p.xyz / p.w);
  mat3 m = mat3(pc.env_from_world[0].xyz, pc.env_from_world[1].xyz, pc.env_from_world[2].xyz);
  out_color = vec4(texture(env, m * world).rgb * pc.scale, 1.0);
}
