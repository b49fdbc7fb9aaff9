#include "render/sky_pass.h"

#include <algorithm>
#include <cstring>

#include <glm/gtc/type_ptr.hpp>

#include "core/error.h"
#include "envmap/envmap_convert.h"
#include "render/shader_compiler.h"
#include "render/vk_check.h"

namespace prt::vk {
namespace {

// The C++ mirror of SkyPush in shaders/sky.frag.
struct SkyPushConstants {
  float ray_from_ndc[16];
  float env_from_world[3][4];
  float scale;
};
static_assert(sizeof(SkyPushConstants) == 116, "must match sky.frag");

const std::vector<VkDescriptorType> kBindings = {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER};

}  // namespace

std::array<std::vector<float>, 6> envmap_cube_faces(const EnvMap& env, int* res_out) {
  std::array<std::vector<float>, 6> faces;
  if (env.layout() == EnvLayout::Cubemap) {
    *res_out = env.face_res();
    for (int f = 0; f < 6; ++f) faces[f] = env.face(f);
    return faces;
  }
  // Face size W/4 keeps the lat-long map's texel density at the equator; ss = 2 averages the
  // denser rows near the poles instead of skipping them.
  const int res = std::clamp(env.width() / 4, 8, 1024);
  *res_out = res;
  EnvMap cube = resample_to_cubemap(env, res, 2);
  for (int f = 0; f < 6; ++f) faces[f] = cube.face(f);
  return faces;
}

SkyPass::SkyPass(const Device& device, const CommandPool& pool, VkRenderPass render_pass,
                 const ShaderLibrary& shaders)
    : device_(device), pool_(pool) {
  set_layout_ = make_set_layout(device_, kBindings);
  layout_ = make_pipeline_layout(device_, set_layout_.get(), sizeof(SkyPushConstants));
  set_ = make_descriptor_set(device_, set_layout_.get(), kBindings);
  ShaderModule vm = make_shader_module(
      device_, compile_glsl(load_shader_source(shaders, "sky.vert", {}), ShaderStage::Vertex));
  ShaderModule fm = make_shader_module(
      device_, compile_glsl(load_shader_source(shaders, "sky.frag", {}), ShaderStage::Fragment));
  GraphicsPipelineDesc d;
  d.render_pass = render_pass;
  d.layout = layout_.get();
  d.vertex = vm.get();
  d.fragment = fm.get();
  d.depth_test = false;
  pipeline_ = make_graphics_pipeline(device_, d);

  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(device_.physical(), VK_FORMAT_R32G32B32A32_SFLOAT, &fp);
  const bool linear = fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  si.maxLod = 0.0f;
  VkSampler s = VK_NULL_HANDLE;
  PRT_VK(vkCreateSampler(device_.handle(), &si, nullptr, &s));
  sampler_ = Sampler(device_.handle(), s);
}

void SkyPass::set_envmap(const EnvMap& env) {
  int res = 0;
  auto faces = envmap_cube_faces(env, &res);
  const size_t texels = static_cast<size_t>(res) * res;
  std::vector<float> rgba(texels * 4 * 6);
  for (int f = 0; f < 6; ++f)
    for (size_t i = 0; i < texels; ++i) {
      float* o = &rgba[(f * texels + i) * 4];
      o[0] = faces[f][i * 3 + 0];
      o[1] = faces[f][i * 3 + 1];
      o[2] = faces[f][i * 3 + 2];
      o[3] = 1.0f;
    }
  cube_ = Image(device_, res, res, VK_FORMAT_R32G32B32A32_SFLOAT,
                VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                VK_IMAGE_ASPECT_COLOR_BIT, true);
  Buffer staging(device_, rgba.size() * sizeof(float), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  std::memcpy(staging.mapped(), rgba.data(), rgba.size() * sizeof(float));
  pool_.submit_and_wait([&](VkCommandBuffer cmd) {
    transition_image(cmd, cube_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, 6, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 6};  // layers = faces, in order
    region.imageExtent = {static_cast<uint32_t>(res), static_cast<uint32_t>(res), 1};
    vkCmdCopyBufferToImage(cmd, staging.handle(), cube_.handle(),
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    transition_image(cmd, cube_.handle(), VK_IMAGE_ASPECT_COLOR_BIT, 6,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  });
  write_combined_image(device_, set_.set, 0, cube_.view(), sampler_.get());
}

void SkyPass::draw(VkCommandBuffer cmd, const SkyDrawParams& p) const {
  PRT_ASSERT(has_envmap(), "SkyPass::draw before set_envmap");
  SkyPushConstants pc{};
  std::memcpy(pc.ray_from_ndc, glm::value_ptr(p.ray_from_ndc), sizeof pc.ray_from_ndc);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) pc.env_from_world[c][r] = p.env_from_world[c][r];
  pc.scale = p.scale;
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set_.set, 0,
                          nullptr);
  vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
                     0, sizeof pc, &pc);
  vkCmdDraw(cmd, 3, 1, 0, 0);
}

}  // namespace prt::vk
