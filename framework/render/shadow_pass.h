// prtlab/render/shadow_pass.h — the hybrid's shadow maps (docs/hybrid.md): one depth-only map per
// extracted light, sampled by the mesh pass's Hybrid and Lights variants with PCF.
//
// Each light j is a direction ω_j (unit, towards the light, already turned by the light
// rotation), its irradiance at normal incidence E_j (RGB: lights.npy's power, ∫ (L − fill) dω)
// and its solid angle Ω_j. The mesh pass shades, per fragment,
//
//     B = PRT(residual) + Σ_j (ρ/π) E_j V_j max(0, n·ω_j)           (lights/light_extraction.h)
//
// with ρ max(0, n·ω_j) computed per vertex (ρ the vertex albedo, n the unit vertex normal) and
// interpolated, and V_j per fragment from map j — the same sum as analysis/hybrid_reference.h's
// light_pixels, whose V_j are shadow rays over the disc.
//
// Map j: an orthographic projection along ω_j fitted to the mesh's bounding box (shadow_frame.h:
// the box's 8 corners in a basis (t, b, ω_j), a square of side s = the larger extent + 2% each
// side, depth 0 at the side nearest the light, 1 at the farthest), kShadowMapSize² texels of
// D32_SFLOAT, drawn every frame (a moving object would need it; the bench times it honestly).
//
// Drawn when the lights or the mesh changed (set_lights, set_mesh), or every frame with
// record(…, redraw = true): a static mesh under a still environment keeps its maps; a moving
// object, or a turning environment, pays the depth passes each frame (`prtlab bench render
// --hybrid` times both).
//
// PCF kernel from the light's size (percentage-closer soft shadows, Fernando 2005): the cone's
// half-angle θ = acos(1 − Ω/2π) (a cap of solid angle Ω); a receiver at depth d_r behind an
// occluder at d_b (world units along ω_j) sees a penumbra of half-width tan θ · (d_r − d_b).
//   1. blocker search, per vertex (prt_shadow_vertex in shadow_coords.comp, a compute pass run
//      after the map is drawn; the mesh pass reads its result as vertex attributes):
//      kShadowSearchTaps gathers of raw depth over a disc of radius tan θ · d_r (the widest
//      penumbra an occluder in front can cast), clamped to [1, 32] texels; d_b = the mean depth
//      of the texels in front of the receiver.
//   2. PCF, per fragment (prt_shadow_pcf): kShadowPcfTaps bilinear depth-compare taps (each a
//      2×2 PCF) on a spiral over the interpolated radius tan θ · (d_r − d_b) (≥ ½ texel):
//      V = their mean.
// A 0.5° sun thus gives a crisp shadow (a sub-texel kernel) and a 10° panel a soft one.
// Why the search runs per vertex: lavapipe runs both sides of every branch (SIMD lanes,
// masked), so each texture read written in a fragment shader is paid by every fragment. With
// both steps per fragment (8 + 16 gathers, as first built) the hybrid at k = 1 measured 15× the
// PRT frame on bunny_city at 1280×720; the penumbra width varies slowly over a surface, so
// vertex rate (54k vertices instead of 0.9M fragments) loses little, and computing it once per
// map (a compute pass, not every frame's vertex shader) took another ~0.1× off. Its trap: a
// triangle larger than the penumbra's variation (a coarse floor) interpolates the kernel
// between its vertices.
// The other choice offered, one kernel of tan θ × the scene's depth extent, needs no search but
// blurs contact shadows as much as the farthest ones (a 2° sun and a 10° panel then looked
// alike in the penumbra test).
// The trap of every shadow map: acne. A receiver compared with its own depth texels shadows
// itself in a moiré wherever the surface is tilted against the light (one texel spans a depth
// range of texel · tan(angle of incidence)), and the wider the kernel, the more of its own
// surface it compares with. Three guards: the rasterizer's slope-scaled depth bias in the depth
// pass, the receiver moved 1.5 texels along its normal before the lookup (normal offset), and a
// comparison bias of (texel + r + texel) × the receiver's slope tan(n, ω_j), capped at 8
// (receiver-plane bias). Too much bias detaches shadows from their casters ("peter-panning"):
// the test against ray-traced visibility (render/tests/shadow_test.cpp) watches both.
//
// Triangles without taps. The taps are most of the hybrid's cost on lavapipe (every fragment
// runs them: a branch skips nothing), yet most fragments of a sunny scene are plainly lit. So
// once the maps are drawn and kept (the first frame that does not redraw them), a compute pass
// (shadow_classify.comp, its header has the bound) sorts the triangles, for the frame's k
// lights, into two index lists: those whose every fragment could find V_j < 1 for some light
// (drawn with the taps), and the rest — each light either unoccluded over the whole footprint
// of every tap any fragment of the triangle can take (V_j = 1 exactly), or below the horizon of
// all three vertices. The second list is drawn with a "lit" pipeline (PRT_SHADOW_LIT in
// prt_mesh_surface.glsl): the lights' share Σ_j (E_j/π) ρ max(0, n·ω_j) per vertex, added to the
// Gouraud PRT radiance, and prt_mesh.frag — PRT's cost, and the same image as the taps with
// V_j = 1 (the fragment stage interpolates exactly those vertex terms). Both lists go out as
// indirect draws (counts from the pass's atomics). A frame that redraws a map drops every
// split and draws all triangles with the taps (a turning environment would pay the pass each
// frame and never use it twice); each k keeps its own split until a map changes.
// Measured (`prtlab bench render --hybrid`, bunny_city order 2, 1280×720, this 2-core EPYC on
// lavapipe): 99 422 of 108 176 triangles need no taps; k = 1 costs 1.07–1.14× the PRT frame,
// against 1.43–1.62× with every triangle tapped in the same process (FrameSettings::
// taps_everywhere). The pass itself costs about one PRT frame (on bunny_city), paid once per
// change of the maps.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "render/shader_library.h"
#include "render/shadow_frame.h"
#include "render/vk_pipeline.h"

namespace prt::vk {

class MeshPass;
struct MeshDrawParams;

inline constexpr int kMaxShadowLights = 4;  ///< lights/light_extraction.h's kMaxLights
/// Blocker-search gathers per vertex (shadow_coords.comp) and compare taps per fragment
/// (prt_mesh_hybrid.frag); shaders/prt_shadow.glsl has the same numbers.
inline constexpr int kShadowSearchTaps = 8;
inline constexpr int kShadowPcfTaps = 6;

/// One light as the shading needs it (render/renderer.h converts ExtractedLight).
struct ShadowLight {
  glm::dvec3 direction{0, 1, 0};  ///< unit, towards the light, already rotated
  glm::dvec3 irradiance{0.0};     ///< E_j RGB: irradiance at normal incidence (lights.npy power)
  double solid_angle = 0;         ///< Ω_j, sr
};

class ShadowPass {
 public:
  ShadowPass(const Device& device, const CommandPool& pool, const ShaderLibrary& shaders);

  /// Set 1 of the mesh pass's Hybrid and Lights variants: 0 the lights (uniform), 1–4 the maps
  /// (compare sampler), 5 the albedo per vertex (storage), 6–9 the maps (raw depth).
  VkDescriptorSetLayout set_layout() const { return set_layout_.get(); }

  /// The mesh's bounding box (the maps' fit), ρ per vertex, and the mesh pass whose positions
  /// and normals the coordinate pass reads (set after its set_mesh).
  void set_mesh(const glm::dvec3& lo, const glm::dvec3& hi, const std::vector<float>& albedo,
                const MeshPass& mesh);
  /// The lights of the next frames (≤ kMaxShadowLights, already rotated).
  void set_lights(const std::vector<ShadowLight>& lights);
  int light_count() const { return count_; }

  /// Record the depth passes of the first `active` lights (outside any render pass, before the
  /// mesh is drawn), each followed by its coordinate pass: each map only if its light or the
  /// mesh changed since it was drawn, or always with redraw.
  void record(VkCommandBuffer cmd, const MeshPass& mesh, int active, bool redraw = false);
  /// What the mesh pass's Hybrid and Lights draws of the first `active` lights need from this
  /// pass, into m: set 1, the shadow attributes — per vertex and light slot j < 4 (u, v,
  /// reference depth, kernel radius in u) as vec4 [V][4], stride 64 bytes, slot j at offset
  /// 16 j — and, when that k has a split (header, "Triangles without taps"), its index lists
  /// and their two indirect draws; without one (a map changed in this frame, or it was never
  /// split) m.split_indices is null.
  void draw_params(int active, MeshDrawParams& m) const;
  /// Triangles in list 0 (taps) and list 1 (none) of that k's split, once the frame that made
  /// it has finished (host-visible counts); {0, 0} without one.
  std::array<size_t, 2> split_triangles(int active) const;

 private:
  const Device& device_;
  const CommandPool& pool_;
  RenderPass depth_pass_;
  DescriptorSetLayout set_layout_;
  DescriptorSet set_;
  PipelineLayout depth_layout_;
  Pipeline depth_pipeline_;
  void bind_map(uint32_t j, const Image& map);
  void write_storage(uint32_t binding, VkBuffer buffer);  ///< into both sets
  Sampler compare_sampler_, depth_sampler_;
  Image placeholder_;
  Image maps_[kMaxShadowLights];
  Framebuffer framebuffers_[kMaxShadowLights];
  Buffer lights_, albedo_, coords_;
  DescriptorSetLayout compute_set_layout_;  ///< set 0 of shadow_coords.comp
  DescriptorSet compute_set_;
  PipelineLayout compute_layout_;
  Pipeline compute_pipeline_;
  Pipeline classify_pipeline_;  ///< shadow_classify.comp, same set and layout
  /// k = active's index lists (list 0 needs the taps, list 1 not), or VK_NULL_HANDLE without
  /// a split; their two VkDrawIndexedIndirectCommand (each with its list's firstIndex) lie in
  /// split_draws_ at split_draws_offset(active).
  VkBuffer split_indices(int active) const;
  VkDeviceSize split_draws_offset(int active) const;
  void make_split_lists();  ///< split_lists_ for max(count_, 1) lights (if not so already)
  Buffer split_lists_;      ///< per k = 1..count: 2 × 3T indices at 6T (k − 1)
  int split_lists_for_ = -1;
  Buffer split_draws_;                       ///< 2 indirect draws per k, host-visible
  bool split_valid_[kMaxShadowLights] = {};  ///< the split of k is for the maps as drawn
  size_t vertices_ = 0, triangles_ = 0;
  ShadowFrame frames_[kMaxShadowLights];
  glm::dvec3 lo_{-1.0}, hi_{1.0};
  int count_ = 0;
  bool dirty_[kMaxShadowLights] = {true, true, true, true};  ///< map j not drawn for these yet
};

}  // namespace prt::vk
