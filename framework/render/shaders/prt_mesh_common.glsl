// prt_mesh_common.glsl — the mesh pass's interface, shared by prt_mesh.vert and prt_mesh.frag.
// Push constants (≤ 128 bytes, the minimum every device guarantees). The C++ mirror is
// MeshPushConstants in framework/render/mesh_pass.cpp: keep the two in sync.
layout(push_constant) uniform MeshPush {
  mat4 view_proj;       // world → clip (Vulkan: depth in [0, 1], y down)
  vec4 lambert_dir;     // SHADING_LAMBERT: xyz = unit direction to the light, w = radiance scale
  uint coeffs;          // K' ≤ stride: SH coefficients used (the --order truncation)
  uint stride;          // K: coefficients stored per vertex in the transfer buffer
  float scale;          // display scale 2^exposure (1 for headless renders: radiance out)
  vec4 eye;             // SHADING_GLOSSY: camera position in xyz (the view direction per vertex)
} pc;
