#version 450
// shadow_classify.comp — per triangle, after the maps of the frame's k lights and their
// coordinates (shadow_coords.comp) were computed: does the triangle need the shadow-map taps?
// (render/shadow_pass.h, "Triangles without taps"). It needs none when, for every light j,
//   - max(0, n·ω_j) is 0 at its three vertices: the light adds 0 anywhere on it (the fragment
//     stage interpolates ρ max(0, n·ω_j) from the vertices); or
//   - every texel any of its fragments' taps read passes that fragment's comparison: V_j = 1
//     exactly. A fragment's lookup s = (uv, ref, w) is the vertices' s_k blended with the
//     fragment's barycentrics (the rasterizer's interpolation, perspective-correct: the weights
//     are the surface's own), so (uv, ref) lies in the plane through the three (uv_k, ref_k),
//     ref = ref_0 + g·(uv − uv_0), and w ≤ max w_k. Its taps at uv + w·spiral (|spiral| < 1),
//     each a bilinear read of the 2×2 texels about it, touch only texels whose centre is within
//     D = max w_k + 1.5 texels of uv (√2 for the 2×2, with room for rounding). So texel t is
//     compared with at most  min(max_k ref_k, ref_0 + g·(c_t − uv_0) + |g| D),  c_t its centre,
//     and t passes every comparison when it holds a depth ≥ that bound + kRefSlack (the
//     interpolation's rounding; LESS_OR_EQUAL passes ref ≤ stored). The texels: the box of the
//     uv_k grown by D. The plane is what lets a surface tilted against the light pass: its
//     depth changes across the triangle far more than the biases, so max ref_k alone would
//     send every tilted floor triangle to the taps. A triangle seen edge-on by the light (the
//     uv_k nearly collinear) keeps the max.
// The box must lie inside the map and hold at most kMaxBoxTexels texels (else: taps; a huge
// triangle is merely drawn with them). Out: the triangle's three indices appended to k's list 0
// (taps) or list 1 (no taps), each at its draw's first_index, and their index counts.
#define PRT_SHADOW_COMPUTE 1
layout(local_size_x = 64) in;

#include "prt_shadow.glsl"

layout(std430, set = 0, binding = 11) readonly buffer PrtNormals { float prt_normal_data[]; };
layout(std430, set = 0, binding = 12) readonly buffer PrtShadowCoords { vec4 prt_shadow_coords[]; };
layout(std430, set = 0, binding = 13) readonly buffer PrtIndices { uint prt_indices[]; };
layout(std430, set = 0, binding = 14) writeonly buffer PrtSplitIndices { uint prt_split[]; };
struct PrtDrawIndexed {  // VkDrawIndexedIndirectCommand
  uint index_count, instance_count, first_index;
  int vertex_offset;
  uint first_instance;
};
layout(std430, set = 0, binding = 15) buffer PrtSplitDraws { PrtDrawIndexed prt_draws[8]; };  // 2 per k
layout(push_constant) uniform ShadowClassifyPush {
  uint triangles;
  uint lights;  // k: the lights the mesh pass shades
} pc;

const int kMaxBoxTexels = 1024;
const float kRefSlack = 1e-6;

float prt_shadow_texel(int j, ivec2 t) {
  if (j == 0) return texelFetch(prt_shadow_depth0, t, 0).r;
  if (j == 1) return texelFetch(prt_shadow_depth1, t, 0).r;
  if (j == 2) return texelFetch(prt_shadow_depth2, t, 0).r;
  return texelFetch(prt_shadow_depth3, t, 0).r;
}

vec3 prt_normal(uint v) {
  return normalize(vec3(prt_normal_data[3u * v], prt_normal_data[3u * v + 1u],
                        prt_normal_data[3u * v + 2u]));
}

/// V_j = 1 for every fragment of the triangle (v0, v1, v2), or the light adds nothing there.
bool prt_no_taps(int j, uvec3 v) {
  vec3 w = prt_lights[j].direction.xyz;
  if (max(dot(prt_normal(v.x), w), 0.0) == 0.0 && max(dot(prt_normal(v.y), w), 0.0) == 0.0 &&
      max(dot(prt_normal(v.z), w), 0.0) == 0.0)
    return true;
  vec4 a = prt_shadow_coords[4u * v.x + uint(j)];
  vec4 b = prt_shadow_coords[4u * v.y + uint(j)];
  vec4 c = prt_shadow_coords[4u * v.z + uint(j)];
  float n = prt_lights[j].extent.x / prt_lights[j].extent.z;  // texels per side
  float reach = max(a.w, max(b.w, c.w)) + 1.5 / n;            // D, in uv
  vec2 lo = min(a.xy, min(b.xy, c.xy)) - reach, hi = max(a.xy, max(b.xy, c.xy)) + reach;
  ivec2 t0 = ivec2(floor(lo * n - 0.5)), t1 = ivec2(floor(hi * n - 0.5)) + 1;
  int size = int(n + 0.5);
  if (any(lessThan(t0, ivec2(0))) || any(greaterThanEqual(t1, ivec2(size)))) return false;
  if ((t1.x - t0.x + 1) * (t1.y - t0.y + 1) > kMaxBoxTexels) return false;
  float ref_max = max(a.z, max(b.z, c.z));
  // The plane ref = a.z + g·(uv − a.xy) through the three lookups (Cramer's rule).
  vec2 e1 = b.xy - a.xy, e2 = c.xy - a.xy;
  float det = e1.x * e2.y - e1.y * e2.x;
  bool plane = abs(det) > 1e-3 / (n * n);  // uv triangle of 5e-4 texel² or more
  vec2 g = vec2(0.0);
  if (plane) g = vec2((b.z - a.z) * e2.y - (c.z - a.z) * e1.y,
                      (c.z - a.z) * e1.x - (b.z - a.z) * e2.x) / det;
  float grow = length(g) * reach;
  for (int y = t0.y; y <= t1.y; ++y)
    for (int x = t0.x; x <= t1.x; ++x) {
      vec2 centre = (vec2(x, y) + 0.5) / n;
      float bound = plane ? min(ref_max, a.z + dot(g, centre - a.xy) + grow) : ref_max;
      if (prt_shadow_texel(j, ivec2(x, y)) < bound + kRefSlack) return false;
    }
  return true;
}

void main() {
  uint t = gl_GlobalInvocationID.x;
  if (t >= pc.triangles) return;
  uvec3 v = uvec3(prt_indices[3u * t], prt_indices[3u * t + 1u], prt_indices[3u * t + 2u]);
  bool taps = false;
  for (int j = 0; j < int(pc.lights) && !taps; ++j) taps = !prt_no_taps(j, v);
  uint list = taps ? 0u : 1u;
  uint at = atomicAdd(prt_draws[2u * (pc.lights - 1u) + list].index_count, 3u) +
            prt_draws[2u * (pc.lights - 1u) + list].first_index;
  prt_split[at] = v.x;
  prt_split[at + 1u] = v.y;
  prt_split[at + 2u] = v.z;
}
