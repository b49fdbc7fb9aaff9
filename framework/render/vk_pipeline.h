// prtlab/render/vk_pipeline.h — the render pass and graphics pipelines from SPIR-V, the few states
// the passes use.
//
// Both passes draw triangles into one colour + one depth attachment with dynamic viewport and
// scissor (so a window resize does not rebuild them). What differs is spelled out in
// GraphicsPipelineDesc; everything else is fixed here (no blending, no MSAA, CCW front faces
// after the projection's Y flip, back faces not culled — imported meshes are not always
// consistently wound, and the PRT look does not depend on it). The render pass they draw in is
// make_render_pass's, for the offscreen target (render/renderer.cpp) and the window's swapchain
// (viewer/swapchain.cpp) alike: those differ only in colour format, its final layout and the
// dependencies.
#pragma once

#include <cstdint>
#include <vector>

#include "render/vk_resources.h"

namespace prt::vk {

ShaderModule make_shader_module(const Device& device, const std::vector<uint32_t>& spirv);

/// Pipeline stages and accesses on one side of a subpass dependency.
struct StageAccess {
  VkPipelineStageFlags stages = 0;
  VkAccessFlags access = 0;
};

/// The one render pass both passes draw in: one subpass, colour attachment 0 (cleared, stored,
/// UNDEFINED → `color_final_layout`) and depth attachment 1 (cleared, not stored, ends in
/// DEPTH_STENCIL_ATTACHMENT_OPTIMAL).
/// `wait_for`: the earlier work the pass's clears and attachment writes wait for (a dependency
/// EXTERNAL → 0 whose destination is colour output + early fragment tests, their writes).
/// `then`: where later work reads the colour attachment (a dependency 0 → EXTERNAL from the
/// colour writes, e.g. {TRANSFER, TRANSFER_READ} for a readback copy); none if its stages are 0.
RenderPass make_render_pass(const Device& device, VkFormat color_format, VkFormat depth_format,
                            VkImageLayout color_final_layout, StageAccess wait_for,
                            StageAccess then = {});

/// A depth-only render pass (the shadow maps, render/shadow_pass.h): depth attachment 0 (cleared
/// to 1, stored, UNDEFINED → SHADER_READ_ONLY_OPTIMAL so the mesh pass samples it). Its
/// dependencies: the clear and depth writes wait for the previous frame's fragment- and
/// compute-shader reads; later fragment and compute shaders wait for this pass's depth writes.
RenderPass make_depth_render_pass(const Device& device, VkFormat depth_format);

struct VertexAttribute {
  uint32_t location, binding;
  VkFormat format;
  uint32_t offset = 0;  ///< bytes from the start of the binding's per-vertex record
};

struct GraphicsPipelineDesc {
  VkRenderPass render_pass = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkShaderModule vertex = VK_NULL_HANDLE, fragment = VK_NULL_HANDLE;
  std::vector<uint32_t> vertex_strides;  ///< one per binding, per-vertex rate
  std::vector<VertexAttribute> attributes;
  bool depth_test = true;    ///< test LESS and write; false: neither
  bool color_output = true;  ///< false: a depth-only pass (fragment may be null)
  /// Rasterizer depth bias (0, 0: off): the shadow maps' slope-scaled bias against acne.
  float depth_bias_constant = 0.0f, depth_bias_slope = 0.0f;
};

Pipeline make_graphics_pipeline(const Device& device, const GraphicsPipelineDesc& desc);
/// A compute pipeline of one shader (entry point main).
Pipeline make_compute_pipeline(const Device& device, VkPipelineLayout layout,
                               VkShaderModule compute);

/// A pipeline layout with one descriptor set layout (may be null) and one push-constant range
/// visible to the vertex and fragment stages.
PipelineLayout make_pipeline_layout(const Device& device, VkDescriptorSetLayout set_layout,
                                    uint32_t push_constant_bytes);
/// The same with sets 0, 1, … = set_layouts (the hybrid's mesh set + lights set), the push
/// constants visible to `stages`.
PipelineLayout make_pipeline_layout(const Device& device,
                                    const std::vector<VkDescriptorSetLayout>& set_layouts,
                                    uint32_t push_constant_bytes,
                                    VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT |
                                                                VK_SHADER_STAGE_FRAGMENT_BIT);

/// A descriptor set layout of `types[i]` at binding i, visible to vertex + fragment stages (or
/// `stages`).
DescriptorSetLayout make_set_layout(const Device& device,
                                    const std::vector<VkDescriptorType>& types,
                                    VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT |
                                                                VK_SHADER_STAGE_FRAGMENT_BIT);

/// A pool holding exactly one set of the given layout's types, and that set allocated.
struct DescriptorSet {
  DescriptorPool pool;
  VkDescriptorSet set = VK_NULL_HANDLE;
};
DescriptorSet make_descriptor_set(const Device& device, VkDescriptorSetLayout layout,
                                  const std::vector<VkDescriptorType>& types);
void write_storage_buffer(const Device& device, VkDescriptorSet set, uint32_t binding,
                          VkBuffer buffer);
void write_uniform_buffer(const Device& device, VkDescriptorSet set, uint32_t binding,
                          VkBuffer buffer);
void write_combined_image(const Device& device, VkDescriptorSet set, uint32_t binding,
                          VkImageView view, VkSampler sampler);

}  // namespace prt::vk
