// prtlab/render/shadow_pass.cpp — the hybrid's shadow maps (shadow_pass.h).
#include "render/shadow_pass.h"

#include <algorithm>
#include <array>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/error.h"
#include "render/mesh_pass.h"
#include "render/shader_compiler.h"
#include "render/vk_check.h"

namespace prt::vk {
namespace {

constexpr VkFormat kShadowFormat = VK_FORMAT_D32_SFLOAT;

constexpr VkDescriptorType kImage = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
// 0 lights, 1–4 the maps (compare sampler), 5 albedo per vertex, 6–9 the maps (raw depth).
const std::vector<VkDescriptorType> kBindings = {
    VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kImage, kImage, kImage, kImage,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kImage, kImage, kImage, kImage};
constexpr uint32_t kCompareBinding = 1, kDepthBinding = 6;
// The compute passes' set: the same bindings, then 10 positions, 11 normals, 12 the
// coordinates, 13 the mesh's indices, 14 the split index lists (two per k = 1..count), 15
// their indirect draws (two per k = 1..4).
std::vector<VkDescriptorType> compute_bindings() {
  std::vector<VkDescriptorType> b = kBindings;
  for (int i = 0; i < 6; ++i) b.push_back(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  return b;
}
constexpr uint32_t kCoordsWorkgroup = 64;  // shadow_coords.comp, shadow_classify.comp local_size_x
struct CoordsPush {                        // shadow_classify.comp: (triangles, lights)
  uint32_t vertices, light;
};

/// One global memory dependency: src (stages, accesses) before dst.
void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src_stages, VkAccessFlags src,
                    VkPipelineStageFlags dst_stages, VkAccessFlags dst) {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = src;
  mb.dstAccessMask = dst;
  vkCmdPipelineBarrier(cmd, src_stages, dst_stages, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

/// One compute pass over `items` (vertices or triangles) with the passes' set and layout.
void dispatch(VkCommandBuffer cmd, VkPipeline pipeline, VkPipelineLayout layout,
              VkDescriptorSet set, const CoordsPush& push, size_t items) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
  vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
  vkCmdDispatch(cmd, static_cast<uint32_t>((items + kCoordsWorkgroup - 1) / kCoordsWorkgroup), 1,
                1);
}

// The C++ mirror of PrtShadowLight / PrtLights in shaders/prt_shadow.glsl (std140).
struct LightBlock {
  float clip_from_world[16];
  float direction[4];   // xyz towards the light, w = tan θ
  float irradiance[4];  // rgb = E_j
  float extent[4];      // x = map side, y = depth range, z = texel (world units)
};
struct LightsBlock {
  LightBlock lights[kMaxShadowLights];
  uint32_t count[4];
};
static_assert(sizeof(LightBlock) == 112 && sizeof(LightsBlock) == 464,
              "must match prt_shadow.glsl");

Buffer device_buffer(const Device& device, const CommandPool& pool, const void* data, size_t bytes,
                     VkBufferUsageFlags usage) {
  Buffer b(device, bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
  upload_buffer(device, pool, b, data, bytes);
  return b;
}

Image depth_image(const Device& device, uint32_t size) {
  return Image(device, size, size, kShadowFormat,
               VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
               VK_IMAGE_ASPECT_DEPTH_BIT);
}

}  // namespace

ShadowPass::ShadowPass(const Device& device, const CommandPool& pool, const ShaderLibrary& shaders)
    : device_(device), pool_(pool) {
  depth_pass_ = make_depth_render_pass(device_, kShadowFormat);
  set_layout_ = make_set_layout(device_, kBindings);
  set_ = make_descriptor_set(device_, set_layout_.get(), kBindings);
  depth_layout_ = make_pipeline_layout(device_, std::vector<VkDescriptorSetLayout>{},
                                       static_cast<uint32_t>(sizeof(float) * 16));
  ShaderModule vm = make_shader_module(
      device_,
      compile_glsl(load_shader_source(shaders, "shadow_depth.vert", {}), ShaderStage::Vertex));
  GraphicsPipelineDesc d;
  d.render_pass = depth_pass_.get();
  d.layout = depth_layout_.get();
  d.vertex = vm.get();
  d.vertex_strides = {sizeof(glm::vec3)};
  d.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT}};
  d.color_output = false;
  // Slope-scaled bias (shadow_pass.h: the acne guard at the source): 1.5 × the depth slope of
  // each triangle plus a few units of D32's resolution.
  d.depth_bias_constant = 4.0f;
  d.depth_bias_slope = 1.5f;
  depth_pipeline_ = make_graphics_pipeline(device_, d);

  compute_set_layout_ = make_set_layout(device_, compute_bindings(), VK_SHADER_STAGE_COMPUTE_BIT);
  compute_set_ = make_descriptor_set(device_, compute_set_layout_.get(), compute_bindings());
  compute_layout_ = make_pipeline_layout(device_, {compute_set_layout_.get()}, sizeof(CoordsPush),
                                         VK_SHADER_STAGE_COMPUTE_BIT);
  ShaderModule cm = make_shader_module(
      device_,
      compile_glsl(load_shader_source(shaders, "shadow_coords.comp", {}), ShaderStage::Compute));
  compute_pipeline_ = make_compute_pipeline(device_, compute_layout_.get(), cm.get());
  ShaderModule km = make_shader_module(
      device_,
      compile_glsl(load_shader_source(shaders, "shadow_classify.comp", {}), ShaderStage::Compute));
  classify_pipeline_ = make_compute_pipeline(device_, compute_layout_.get(), km.get());

  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(device_.physical(), kShadowFormat, &fp);
  const bool linear = fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
  auto make_sampler = [&](bool compare) {
    VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    // compare: texture(sampler2DShadow, (uv, ref)) = the bilinear weight of the texels with
    // ref ≤ stored (a 2×2 PCF per tap; nearest where D32 cannot be filtered). Raw: for
    // textureGather, which reads the 2×2 texels themselves.
    si.magFilter = si.minFilter = compare && linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
    si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    si.borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;  // depth 1 outside the map: lit
    si.compareEnable = compare ? VK_TRUE : VK_FALSE;
    si.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    si.maxLod = 0.0f;
    VkSampler s = VK_NULL_HANDLE;
    PRT_VK(vkCreateSampler(device_.handle(), &si, nullptr, &s));
    return Sampler(device_.handle(), s);
  };
  compare_sampler_ = make_sampler(true);
  depth_sampler_ = make_sampler(false);

  // Every binding is always written: unused maps are a 1×1 placeholder in the sampled layout.
  placeholder_ = depth_image(device_, 1);
  pool_.submit_and_wait([&](VkCommandBuffer cmd) {
    transition_image(cmd, placeholder_.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, 1,
                     VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  });
  for (uint32_t j = 0; j < kMaxShadowLights; ++j) bind_map(j, placeholder_);
  const float zero[16] = {};
  albedo_ = device_buffer(device_, pool_, zero, sizeof zero, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  write_storage(5, albedo_.handle());
  coords_ = device_buffer(device_, pool_, zero, sizeof zero,
                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  for (uint32_t b = 10; b <= 15; ++b)
    write_storage_buffer(device_, compute_set_.set, b, coords_.handle());
  set_lights({});
}

void ShadowPass::write_storage(uint32_t binding, VkBuffer buffer) {
  write_storage_buffer(device_, set_.set, binding, buffer);
  write_storage_buffer(device_, compute_set_.set, binding, buffer);
}

void ShadowPass::set_mesh(const glm::dvec3& lo, const glm::dvec3& hi,
                          const std::vector<float>& albedo, const MeshPass& mesh) {
  lo_ = lo;
  hi_ = hi;
  vertices_ = mesh.vertex_count();
  PRT_ASSERT(albedo.size() == vertices_ && vertices_ > 0, "one albedo per mesh vertex");
  albedo_ = device_buffer(device_, pool_, albedo.data(), albedo.size() * sizeof(float),
                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  write_storage(5, albedo_.handle());
  const VkDeviceSize bytes = static_cast<VkDeviceSize>(vertices_) * kMaxShadowLights * 16;
  coords_ = Buffer(device_, bytes,
                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, false);
  write_storage_buffer(device_, compute_set_.set, 10, mesh.positions_buffer());
  write_storage_buffer(device_, compute_set_.set, 11, mesh.normals_buffer());
  write_storage_buffer(device_, compute_set_.set, 12, coords_.handle());
  triangles_ = mesh.index_count() / 3;
  split_draws_ = Buffer(device_, 2 * kMaxShadowLights * sizeof(VkDrawIndexedIndirectCommand),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                            VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                        true);  // host-visible: split_triangles() reads the counts
  write_storage_buffer(device_, compute_set_.set, 13, mesh.indices_buffer());
  write_storage_buffer(device_, compute_set_.set, 15, split_draws_.handle());
  split_lists_for_ = -1;
  make_split_lists();
  for (bool& d : dirty_) d = true;
  for (bool& v : split_valid_) v = false;
}

void ShadowPass::set_lights(const std::vector<ShadowLight>& lights) {
  PRT_ASSERT(lights.size() <= static_cast<size_t>(kMaxShadowLights), "at most 4 shadow maps");
  LightsBlock block{};
  count_ = static_cast<int>(lights.size());
  block.count[0] = static_cast<uint32_t>(count_);
  for (int j = 0; j < count_; ++j) {
    const ShadowLight& l = lights[j];
    frames_[j] = fit_shadow_frame(l.direction, lo_, hi_);
    LightBlock& b = block.lights[j];
    std::memcpy(b.clip_from_world, glm::value_ptr(frames_[j].clip_from_world), 64);
    const glm::dvec3 w = glm::normalize(l.direction);
    b.direction[0] = static_cast<float>(w.x);
    b.direction[1] = static_cast<float>(w.y);
    b.direction[2] = static_cast<float>(w.z);
    b.direction[3] = static_cast<float>(light_tan_half_angle(l.solid_angle));
    for (int c = 0; c < 3; ++c) b.irradiance[c] = static_cast<float>(l.irradiance[c]);
    b.extent[0] = frames_[j].side;
    b.extent[1] = frames_[j].depth_range;
    b.extent[2] = frames_[j].texel;
    if (!maps_[j].handle()) {
      maps_[j] = depth_image(device_, kShadowMapSize);
      VkImageView view = maps_[j].view();
      VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
      fi.renderPass = depth_pass_.get();
      fi.attachmentCount = 1;
      fi.pAttachments = &view;
      fi.width = fi.height = kShadowMapSize;
      fi.layers = 1;
      VkFramebuffer fb = VK_NULL_HANDLE;
      PRT_VK(vkCreateFramebuffer(device_.handle(), &fi, nullptr, &fb));
      framebuffers_[j] = Framebuffer(device_.handle(), fb);
      // Sampled before its first depth pass only if a frame skipped record(): never, but the
      // layout must be valid when the descriptor is written.
      pool_.submit_and_wait([&](VkCommandBuffer cmd) {
        transition_image(cmd, maps_[j].handle(), VK_IMAGE_ASPECT_DEPTH_BIT, 1,
                         VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
      });
    }
    bind_map(j, maps_[j]);
  }
  for (int j = count_; j < kMaxShadowLights; ++j) bind_map(j, placeholder_);
  for (bool& d : dirty_) d = true;
  for (bool& v : split_valid_) v = false;
  make_split_lists();
  lights_ = device_buffer(device_, pool_, &block, sizeof block, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  write_uniform_buffer(device_, set_.set, 0, lights_.handle());
  write_uniform_buffer(device_, compute_set_.set, 0, lights_.handle());
}

void ShadowPass::make_split_lists() {
  // Here, outside any command buffer's recording, and never in record(): a descriptor written
  // while lavapipe records crashed its queue thread now and then (seen in 12 of 12 runs of the
  // RenderHybrid tests), and every binding must name a live buffer whenever the set is bound.
  const int lights = std::max(count_, 1);
  if (triangles_ == 0 || split_lists_for_ == lights) return;
  split_lists_ =
      Buffer(device_, static_cast<VkDeviceSize>(lights) * 6 * triangles_ * sizeof(uint32_t),
             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDEX_BUFFER_BIT, false);
  write_storage_buffer(device_, compute_set_.set, 14, split_lists_.handle());
  split_lists_for_ = lights;
  for (bool& v : split_valid_) v = false;
}

void ShadowPass::bind_map(uint32_t j, const Image& map) {
  for (VkDescriptorSet set : {set_.set, compute_set_.set}) {
    write_combined_image(device_, set, kCompareBinding + j, map.view(), compare_sampler_.get());
    write_combined_image(device_, set, kDepthBinding + j, map.view(), depth_sampler_.get());
  }
}

void ShadowPass::record(VkCommandBuffer cmd, const MeshPass& mesh, int active, bool redraw) {
  bool any = false;
  for (int j = 0; j < std::min(active, count_); ++j) {
    if (!dirty_[j] && !redraw) continue;
    dirty_[j] = false;
    VkClearValue clear{};
    clear.depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    bi.renderPass = depth_pass_.get();
    bi.framebuffer = framebuffers_[j].get();
    bi.renderArea = {{0, 0}, {kShadowMapSize, kShadowMapSize}};
    bi.clearValueCount = 1;
    bi.pClearValues = &clear;
    vkCmdBeginRenderPass(cmd, &bi, VK_SUBPASS_CONTENTS_INLINE);
    VkViewport vp{0, 0, static_cast<float>(kShadowMapSize), static_cast<float>(kShadowMapSize),
                  0, 1};
    VkRect2D sc{{0, 0}, {kShadowMapSize, kShadowMapSize}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, depth_pipeline_.get());
    vkCmdPushConstants(cmd, depth_layout_.get(),
                       VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, 64,
                       glm::value_ptr(frames_[j].clip_from_world));
    mesh.draw_positions(cmd);
    vkCmdEndRenderPass(cmd);
    if (!any)  // the previous frame's attribute reads before this frame's coordinate writes
      memory_barrier(cmd, VK_PIPELINE_STAGE_VERTEX_INPUT_BIT, VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT,
                     VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
    any = true;
    // Light j's coordinates per vertex from its map (the render pass's dependency orders the
    // depth writes before these compute reads).
    dispatch(cmd, compute_pipeline_.get(), compute_layout_.get(), compute_set_.set,
             {static_cast<uint32_t>(vertices_), static_cast<uint32_t>(j)}, vertices_);
  }
  // The triangles' split for these k maps ("Triangles without taps" in the header), one per k,
  // kept until a map changes. Not in a frame that drew a map: a map redrawn every frame (a
  // turning environment) would pay the split every frame and never use it twice, so such
  // frames draw every triangle with the taps, and the first frame that keeps its maps splits.
  const int k = std::min(active, count_);
  if (any) {
    for (bool& v : split_valid_) v = false;
  } else if (k > 0 && triangles_ > 0 && !split_valid_[k - 1]) {
    // The previous frame's index and indirect reads, and its coordinate writes, first.
    memory_barrier(
        cmd,
        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_VERTEX_INPUT_BIT |
            VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT,
        VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_INDEX_READ_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT,
        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
        VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT);
    // k's lists at 6T (k − 1) in split_lists_: taps first, then 3T further the others.
    const uint32_t first = static_cast<uint32_t>(6 * triangles_ * (k - 1)),
                   second = first + static_cast<uint32_t>(3 * triangles_);
    const VkDrawIndexedIndirectCommand draws[2] = {{0, 1, first, 0, 0}, {0, 1, second, 0, 0}};
    vkCmdUpdateBuffer(cmd, split_draws_.handle(), split_draws_offset(k), sizeof draws, draws);
    memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    dispatch(cmd, classify_pipeline_.get(), compute_layout_.get(), compute_set_.set,
             {static_cast<uint32_t>(triangles_), static_cast<uint32_t>(k)}, triangles_);
    split_valid_[k - 1] = true;
    any = true;
  }
  if (!any) return;
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT |
                     VK_PIPELINE_STAGE_HOST_BIT,
                 VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_INDEX_READ_BIT |
                     VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_HOST_READ_BIT);
}

void ShadowPass::draw_params(int active, MeshDrawParams& m) const {
  m.lights = set_.set;
  m.shadow_coords = coords_.handle();
  m.split_indices = split_indices(active);
  m.split_draws = split_draws_.handle();
  m.split_draws_offset = split_draws_offset(active);
}

VkBuffer ShadowPass::split_indices(int active) const {
  const int k = std::min(active, count_);
  return k > 0 && split_valid_[k - 1] ? split_lists_.handle() : VK_NULL_HANDLE;
}

VkDeviceSize ShadowPass::split_draws_offset(int active) const {
  const int k = std::max(std::min(active, count_), 1);
  return static_cast<VkDeviceSize>(k - 1) * 2 * sizeof(VkDrawIndexedIndirectCommand);
}

std::array<size_t, 2> ShadowPass::split_triangles(int active) const {
  if (!split_indices(active) || !split_draws_.mapped()) return {0, 0};
  VkDrawIndexedIndirectCommand d[2];
  std::memcpy(d, static_cast<const char*>(split_draws_.mapped()) + split_draws_offset(active),
              sizeof d);
  return {d[0].indexCount / 3u, d[1].indexCount / 3u};
}

}  // namespace prt::vk
