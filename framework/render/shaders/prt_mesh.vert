#version 450
// prt_mesh.vert — the mesh pass: per-vertex PRT diffuse shading (or plain Lambert).
//
// Variants (defines inserted by the framework after #version; one source, no copies):
//   SHADING_PRT      B = prt_shade_diffuse(vertex, K')  — the student's Part 5, included from
//                    the lesson's shader directory (reference/ or assignments/shaders/)
//   SHADING_LAMBERT  B = max(0, n·l) · w: the bench's baseline, same pipeline and buffers
//   PRT_DIFFERENCE   B = |B(student transfer) − B(reference transfer)| (the viewer's diff view)
// The transfer buffer holds T[v*K + k] (float32, [V, K] row-major as in transfer_<mode>.npy).
// The light ([K, 3] as in light.npy, already rotated by the light rotation) is a uniform buffer
// of K vec4 (PRT_LIGHT_COEFFS = K, set by the framework): the same for every vertex, so the
// GPU (and lavapipe) reads it as constants instead of per-vertex storage-buffer gathers.
// B is linear outgoing radiance: ρ/π is inside T, and no tone mapping happens here.

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 0) out vec3 out_radiance;

layout(std430, set = 0, binding = 0) readonly buffer PrtTransfer { float prt_transfer_data[]; };
layout(std140, set = 0, binding = 1) uniform PrtLight { vec4 prt_light_data[PRT_LIGHT_COEFFS]; };
#ifdef PRT_DIFFERENCE
layout(std430, set = 0, binding = 2) readonly buffer PrtTransferRef { float prt_transfer_ref[]; };
uint prt_bank = 0u;  // which transfer prt_transfer() reads: 0 student, 1 reference
#endif

#include "prt_mesh_common.glsl"

/// Transfer coefficient k of vertex `vertex` (k < pc.stride).
float prt_transfer(uint vertex, uint k) {
  uint i = vertex * pc.stride + k;
#ifdef PRT_DIFFERENCE
  if (prt_bank == 1u) return prt_transfer_ref[i];
#endif
  return prt_transfer_data[i];
}

/// Light coefficient k as linear RGB.
vec3 prt_light(uint k) { return prt_light_data[k].rgb; }

#include "prt_diffuse.glsl"

void main() {
  gl_Position = pc.view_proj * vec4(in_position, 1.0);
  uint vertex = uint(gl_VertexIndex);
#if defined(SHADING_LAMBERT)
  out_radiance = vec3(max(dot(normalize(in_normal), pc.lambert_dir.xyz), 0.0) * pc.lambert_dir.w);
#elif defined(PRT_DIFFERENCE)
  vec3 student = prt_shade_diffuse(vertex, pc.coeffs);
  prt_bank = 1u;
  vec3 reference = prt_shade_diffuse(vertex, pc.coeffs);
  out_radiance = abs(student - reference);
#else
  out_radiance = prt_shade_diffuse(vertex, pc.coeffs);
#endif
}
