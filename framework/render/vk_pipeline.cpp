#include "render/vk_pipeline.h"

#include "render/vk_check.h"

namespace prt::vk {

ShaderModule make_shader_module(const Device& device, const std::vector<uint32_t>& spirv) {
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = spirv.size() * sizeof(uint32_t);
  ci.pCode = spirv.data();
  VkShaderModule m = VK_NULL_HANDLE;
  PRT_VK(vkCreateShaderModule(device.handle(), &ci, nullptr, &m));
  return ShaderModule(device.handle(), m);
}

RenderPass make_render_pass(const Device& device, VkFormat color_format, VkFormat depth_format,
                            VkImageLayout color_final_layout, StageAccess wait_for,
                            StageAccess then) {
  VkAttachmentDescription att[2]{};
  att[0].format = color_format;
  att[0].samples = VK_SAMPLE_COUNT_1_BIT;
  att[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  att[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  att[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  att[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  att[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  att[0].finalLayout = color_final_layout;
  att[1] = att[0];
  att[1].format = depth_format;
  att[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  att[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.colorAttachmentCount = 1;
  sub.pColorAttachments = &color_ref;
  sub.pDepthStencilAttachment = &depth_ref;
  VkSubpassDependency deps[2]{};
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask = wait_for.stages;
  deps[0].srcAccessMask = wait_for.access;
  deps[0].dstStageMask =
      VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT;
  deps[0].dstAccessMask =
      VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].dstStageMask = then.stages;
  deps[1].dstAccessMask = then.access;
  VkRenderPassCreateInfo ci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  ci.attachmentCount = 2;
  ci.pAttachments = att;
  ci.subpassCount = 1;
  ci.pSubpasses = &sub;
  ci.dependencyCount = then.stages ? 2 : 1;
  ci.pDependencies = deps;
  VkRenderPass rp = VK_NULL_HANDLE;
  PRT_VK(vkCreateRenderPass(device.handle(), &ci, nullptr, &rp));
  return RenderPass(device.handle(), rp);
}

RenderPass make_depth_render_pass(const Device& device, VkFormat depth_format) {
  VkAttachmentDescription att{};
  att.format = depth_format;
  att.samples = VK_SAMPLE_COUNT_1_BIT;
  att.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  att.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  att.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  att.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  att.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  att.finalLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  VkAttachmentReference depth_ref{0, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.pDepthStencilAttachment = &depth_ref;
  VkSubpassDependency deps[2]{};
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask =
      VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  deps[0].srcAccessMask = VK_ACCESS_SHADER_READ_BIT;
  deps[0].dstStageMask =
      VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[0].dstAccessMask =
      VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask =
      VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[1].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  deps[1].dstStageMask =
      VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  deps[1].dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
  VkRenderPassCreateInfo ci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  ci.attachmentCount = 1;
  ci.pAttachments = &att;
  ci.subpassCount = 1;
  ci.pSubpasses = &sub;
  ci.dependencyCount = 2;
  ci.pDependencies = deps;
  VkRenderPass rp = VK_NULL_HANDLE;
  PRT_VK(vkCreateRenderPass(device.handle(), &ci, nullptr, &rp));
  return RenderPass(device.handle(), rp);
}

Pipeline make_graphics_pipeline(const Device& device, const GraphicsPipelineDesc& d) {
  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0].sType = stages[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = d.vertex;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = d.fragment;
  stages[1].pName = "main";

  std::vector<VkVertexInputBindingDescription> bindings;
  for (uint32_t i = 0; i < d.vertex_strides.size(); ++i)
    bindings.push_back({i, d.vertex_strides[i], VK_VERTEX_INPUT_RATE_VERTEX});
  std::vector<VkVertexInputAttributeDescription> attrs;
  for (const auto& a : d.attributes) attrs.push_back({a.location, a.binding, a.format, a.offset});
  VkPipelineVertexInputStateCreateInfo vin{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vin.vertexBindingDescriptionCount = static_cast<uint32_t>(bindings.size());
  vin.pVertexBindingDescriptions = bindings.data();
  vin.vertexAttributeDescriptionCount = static_cast<uint32_t>(attrs.size());
  vin.pVertexAttributeDescriptions = attrs.data();

  VkPipelineInputAssemblyStateCreateInfo ia{
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo rs{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{
      VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = d.depth_test ? VK_TRUE : VK_FALSE;
  ds.depthWriteEnable = d.depth_test ? VK_TRUE : VK_FALSE;
  ds.depthCompareOp = VK_COMPARE_OP_LESS;
  VkPipelineColorBlendAttachmentState blend{};
  blend.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                         VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &blend;
  VkDynamicState dyn_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dyn.dynamicStateCount = 2;
  dyn.pDynamicStates = dyn_states;

  if (!d.color_output) cb.attachmentCount = 0;
  if (d.depth_bias_constant != 0.0f || d.depth_bias_slope != 0.0f) {
    rs.depthBiasEnable = VK_TRUE;
    rs.depthBiasConstantFactor = d.depth_bias_constant;
    rs.depthBiasSlopeFactor = d.depth_bias_slope;
  }

  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  ci.stageCount = d.fragment ? 2 : 1;
  ci.pStages = stages;
  ci.pVertexInputState = &vin;
  ci.pInputAssemblyState = &ia;
  ci.pViewportState = &vp;
  ci.pRasterizationState = &rs;
  ci.pMultisampleState = &ms;
  ci.pDepthStencilState = &ds;
  ci.pColorBlendState = &cb;
  ci.pDynamicState = &dyn;
  ci.layout = d.layout;
  ci.renderPass = d.render_pass;
  VkPipeline p = VK_NULL_HANDLE;
  PRT_VK(vkCreateGraphicsPipelines(device.handle(), VK_NULL_HANDLE, 1, &ci, nullptr, &p));
  return Pipeline(device.handle(), p);
}

Pipeline make_compute_pipeline(const Device& device, VkPipelineLayout layout,
                               VkShaderModule compute) {
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = compute;
  ci.stage.pName = "main";
  ci.layout = layout;
  VkPipeline p = VK_NULL_HANDLE;
  PRT_VK(vkCreateComputePipelines(device.handle(), VK_NULL_HANDLE, 1, &ci, nullptr, &p));
  return Pipeline(device.handle(), p);
}

PipelineLayout make_pipeline_layout(const Device& device, VkDescriptorSetLayout set_layout,
                                    uint32_t push_constant_bytes) {
  std::vector<VkDescriptorSetLayout> layouts;
  if (set_layout) layouts.push_back(set_layout);
  return make_pipeline_layout(device, layouts, push_constant_bytes);
}

PipelineLayout make_pipeline_layout(const Device& device,
                                    const std::vector<VkDescriptorSetLayout>& set_layouts,
                                    uint32_t push_constant_bytes, VkShaderStageFlags stages) {
  VkPushConstantRange range{stages, 0, push_constant_bytes};
  VkPipelineLayoutCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  ci.setLayoutCount = static_cast<uint32_t>(set_layouts.size());
  ci.pSetLayouts = set_layouts.data();
  ci.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
  ci.pPushConstantRanges = &range;
  VkPipelineLayout l = VK_NULL_HANDLE;
  PRT_VK(vkCreatePipelineLayout(device.handle(), &ci, nullptr, &l));
  return PipelineLayout(device.handle(), l);
}

DescriptorSetLayout make_set_layout(const Device& device,
                                    const std::vector<VkDescriptorType>& types,
                                    VkShaderStageFlags stages) {
  std::vector<VkDescriptorSetLayoutBinding> b(types.size());
  for (uint32_t i = 0; i < types.size(); ++i) b[i] = {i, types[i], 1, stages, nullptr};
  VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  ci.bindingCount = static_cast<uint32_t>(b.size());
  ci.pBindings = b.data();
  VkDescriptorSetLayout l = VK_NULL_HANDLE;
  PRT_VK(vkCreateDescriptorSetLayout(device.handle(), &ci, nullptr, &l));
  return DescriptorSetLayout(device.handle(), l);
}

DescriptorSet make_descriptor_set(const Device& device, VkDescriptorSetLayout layout,
                                  const std::vector<VkDescriptorType>& types) {
  std::vector<VkDescriptorPoolSize> sizes;
  for (auto t : types) sizes.push_back({t, 1});
  VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pi.maxSets = 1;
  pi.poolSizeCount = static_cast<uint32_t>(sizes.size());
  pi.pPoolSizes = sizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  PRT_VK(vkCreateDescriptorPool(device.handle(), &pi, nullptr, &pool));
  DescriptorSet out{DescriptorPool(device.handle(), pool), VK_NULL_HANDLE};
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = pool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &layout;
  PRT_VK(vkAllocateDescriptorSets(device.handle(), &ai, &out.set));
  return out;
}

namespace {

/// One descriptor of `type` at `binding`; `buffer` or `image` is its info, the other null.
void write_descriptor(const Device& device, VkDescriptorSet set, uint32_t binding,
                      VkDescriptorType type, const VkDescriptorBufferInfo* buffer,
                      const VkDescriptorImageInfo* image) {
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = set;
  w.dstBinding = binding;
  w.descriptorCount = 1;
  w.descriptorType = type;
  w.pBufferInfo = buffer;
  w.pImageInfo = image;
  vkUpdateDescriptorSets(device.handle(), 1, &w, 0, nullptr);
}

}  // namespace

void write_storage_buffer(const Device& device, VkDescriptorSet set, uint32_t binding,
                          VkBuffer buffer) {
  VkDescriptorBufferInfo bi{buffer, 0, VK_WHOLE_SIZE};
  write_descriptor(device, set, binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &bi, nullptr);
}

void write_uniform_buffer(const Device& device, VkDescriptorSet set, uint32_t binding,
                          VkBuffer buffer) {
  VkDescriptorBufferInfo bi{buffer, 0, VK_WHOLE_SIZE};
  write_descriptor(device, set, binding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &bi, nullptr);
}

void write_combined_image(const Device& device, VkDescriptorSet set, uint32_t binding,
                          VkImageView view, VkSampler sampler) {
  VkDescriptorImageInfo ii{sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  write_descriptor(device, set, binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, nullptr, &ii);
}

}  // namespace prt::vk
