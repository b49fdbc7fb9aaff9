#include "render/mesh_pass.h"

#include <algorithm>
#include <cstring>

#include <glm/gtc/type_ptr.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "render/vk_check.h"

namespace prt::vk {
namespace {

// The C++ mirror of MeshPush in shaders/prt_mesh_common.glsl (std430 push-constant layout).
struct MeshPushConstants {
  float view_proj[16];
  float lambert_dir[4];
  uint32_t coeffs;
  uint32_t stride;
  float scale;
  float pad_;    // std430: the vec4 below starts at offset 96
  float eye[4];  // PrtGlossy: camera position (xyz)
};
static_assert(sizeof(MeshPushConstants) == 112, "must match prt_mesh_common.glsl");

// 0 transfer, 1 light, 2 reference transfer, 3–5 glossy matrices, rows, factors.
const std::vector<VkDescriptorType> kBindings = {
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};

/// The entry point of each MeshShading (framework/render/shaders; render/shader_library.h).
const char* entry_point(MeshShading shading) {
  switch (shading) {
    case MeshShading::Prt:
      return "prt_mesh_prt.vert";
    case MeshShading::Lambert:
      return "prt_mesh_lambert.vert";
    case MeshShading::PrtDifference:
      return "prt_mesh_difference.vert";
    case MeshShading::PrtGlossy:
      return "prt_mesh_glossy.vert";
    case MeshShading::Hybrid:
      return "prt_mesh_hybrid.vert";
    case MeshShading::Lights:
      return "prt_mesh_lights.vert";
  }
  return "prt_mesh_prt.vert";
}

std::string mib(size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

}  // namespace

void check_storage_buffer_size(size_t bytes, size_t limit, const std::string& device_name,
                               const char* what, const std::string& source) {
  if (bytes <= limit) return;
  throw InputError(source, "shape",
                   std::string("the ") + what + " buffer is " + mib(bytes) + " (" +
                       std::to_string(bytes) + " bytes) but this Vulkan device (" + device_name +
                       ") binds at most " + mib(limit) +
                       " as one storage buffer (maxStorageBufferRange); use a lower --order "
                       "(or precompute with one) or a mesh with fewer vertices");
}

MeshPass::MeshPass(const Device& device, const CommandPool& pool, VkRenderPass render_pass,
                   ShaderLibrary shaders)
    : device_(device), pool_(pool), render_pass_(render_pass), shaders_(std::move(shaders)) {
  set_layout_ = make_set_layout(device_, kBindings);
  layout_ = make_pipeline_layout(device_, set_layout_.get(), sizeof(MeshPushConstants));
  set_ = make_descriptor_set(device_, set_layout_.get(), kBindings);
  // Placeholders so the set is always complete (Lambert reads none of them).
  float zeros[4] = {0, 0, 0, 0};
  transfer_ = make_storage(zeros, sizeof zeros, "transfer", "");
  transfer_ref_ = make_storage(zeros, sizeof zeros, "transfer", "");
  light_ = make_uniform(zeros, sizeof zeros, "");
  write_storage_buffer(device_, set_.set, 0, transfer_.handle());
  write_uniform_buffer(device_, set_.set, 1, light_.handle());
  write_storage_buffer(device_, set_.set, 2, transfer_ref_.handle());
  glossy_matrices_ = make_storage(zeros, sizeof zeros, "glossy transfer", "");
  glossy_rows_ = make_storage(zeros, sizeof zeros, "glossy rows", "");
  glossy_factors_ = make_storage(zeros, sizeof zeros, "glossy factors", "");
  write_storage_buffer(device_, set_.set, 3, glossy_matrices_.handle());
  write_storage_buffer(device_, set_.set, 4, glossy_rows_.handle());
  write_storage_buffer(device_, set_.set, 5, glossy_factors_.handle());
}

void MeshPass::attach_lights(VkDescriptorSetLayout lights_layout) {
  lights_layout_ =
      make_pipeline_layout(device_, {set_layout_.get(), lights_layout}, sizeof(MeshPushConstants));
}

void MeshPass::draw_positions(VkCommandBuffer cmd) const {
  PRT_ASSERT(index_count_ > 0, "MeshPass::draw_positions before set_mesh");
  VkBuffer vb = positions_.handle();
  VkDeviceSize offset = 0;
  vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
  vkCmdBindIndexBuffer(cmd, indices_.handle(), 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd, index_count_, 1, 0, 0, 0);
}

Buffer MeshPass::make_storage(const void* data, size_t bytes, const char* what,
                              const std::string& source) const {
  check_storage_buffer_size(bytes, device_.limits().maxStorageBufferRange,
                            device_.properties().deviceName, what, source);
  Buffer b(device_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
           false);
  upload_buffer(device_, pool_, b, data, bytes);
  return b;
}

Buffer MeshPass::make_uniform(const void* data, size_t bytes, const std::string& source) const {
  const size_t limit = device_.limits().maxUniformBufferRange;
  if (bytes > limit)
    throw InputError(source, "shape",
                     "the light needs " + mib(bytes) +
                         " as a uniform buffer but this Vulkan device (" +
                         std::string(device_.properties().deviceName) + ") allows " + mib(limit) +
                         " (maxUniformBufferRange); use a lower --order");
  Buffer b(device_, bytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
           false);
  upload_buffer(device_, pool_, b, data, bytes);
  return b;
}

void MeshPass::set_mesh(const Mesh& mesh) {
  PRT_ASSERT(mesh.normals.size() == mesh.positions.size(), "mesh normals/positions mismatch");
  vertices_ = mesh.vertex_count();
  index_count_ = static_cast<uint32_t>(mesh.indices.size());
  auto upload = [&](const void* data, size_t bytes, VkBufferUsageFlags usage) {
    Buffer b(device_, bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
    upload_buffer(device_, pool_, b, data, bytes);
    return b;
  };
  // Storage too: the hybrid's coordinate pass reads them (render/shadow_pass.h).
  const VkBufferUsageFlags vs =
      VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  positions_ = upload(mesh.positions.data(), vertices_ * sizeof(glm::vec3), vs);
  normals_ = upload(mesh.normals.data(), vertices_ * sizeof(glm::vec3), vs);
  indices_ = upload(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t),
                    VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  coeffs_ = 0;
  transfer_attributes_ = 0;
  glossy_bands_ = 0;
}

void MeshPass::set_transfer(const std::vector<float>& transfer, int coeffs,
                            const std::string& source, const std::vector<float>* reference) {
  PRT_ASSERT(coeffs > 0 && transfer.size() == vertices_ * static_cast<size_t>(coeffs),
             "transfer size must be V*K (checked by the caller against the mesh)");
  transfer_ = make_storage(transfer.data(), transfer.size() * sizeof(float), "transfer", source);
  write_storage_buffer(device_, set_.set, 0, transfer_.handle());
  has_reference_ = reference != nullptr;
  if (reference) {
    PRT_ASSERT(reference->size() == transfer.size(), "reference transfer shape mismatch");
    transfer_ref_ =
        make_storage(reference->data(), reference->size() * sizeof(float), "transfer", source);
    write_storage_buffer(device_, set_.set, 2, transfer_ref_.handle());
  }
  // The same T as ⌈K/4⌉ vec4 attributes per vertex, zero-padded, if position, normal and
  // these fit the device's limits (Vulkan guarantees 16 attributes and a 2048-byte stride).
  const int n_attr = (coeffs + 3) / 4;
  const auto& lim = device_.limits();
  transfer_attributes_ = 0;
  transfer_attr_ = Buffer{};
  if (2 + static_cast<uint32_t>(n_attr) <= lim.maxVertexInputAttributes &&
      16u * static_cast<uint32_t>(n_attr) <= lim.maxVertexInputBindingStride &&
      3 <= lim.maxVertexInputBindings) {
    const size_t row = 4 * static_cast<size_t>(n_attr);
    std::vector<float> padded(vertices_ * row, 0.0f);
    for (size_t v = 0; v < vertices_; ++v)
      std::memcpy(&padded[v * row], &transfer[v * coeffs], coeffs * sizeof(float));
    const size_t bytes = padded.size() * sizeof(float);
    transfer_attr_ =
        Buffer(device_, bytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
               false);
    upload_buffer(device_, pool_, transfer_attr_, padded.data(), bytes);
    transfer_attributes_ = n_attr;
  }
  coeffs_ = coeffs;
  glossy_bands_ = 0;  // glossy arrays belong to one transfer: set_glossy again
}

void MeshPass::set_light(const std::vector<float>& light) {
  PRT_ASSERT(light.size() == static_cast<size_t>(coeffs_) * 3, "light must be [K, 3]");
  std::vector<float> padded(static_cast<size_t>(coeffs_) * 4, 0.0f);  // std140: vec4 per k
  for (int k = 0; k < coeffs_; ++k)
    for (int c = 0; c < 3; ++c) padded[k * 4 + c] = light[k * 3 + c];
  light_ = make_uniform(padded.data(), padded.size() * sizeof(float), "light.npy");
  write_uniform_buffer(device_, set_.set, 1, light_.handle());
}

void MeshPass::set_glossy(const std::vector<float>& matrices, const std::vector<int32_t>& rows,
                          const std::vector<float>& factors, int bands, const std::string& source) {
  const size_t kk = static_cast<size_t>(coeffs_) * coeffs_;
  PRT_ASSERT(kk > 0 && matrices.size() % kk == 0, "glossy matrices [Vg, K, K]");
  bind_glossy(matrices.data(), matrices.size() * sizeof(float), matrices.size() / kk, false, rows,
              factors, bands, source);
}

void MeshPass::set_glossy_f16(const std::vector<uint16_t>& half_matrices,
                              const std::vector<int32_t>& rows, const std::vector<float>& factors,
                              int bands, const std::string& source) {
  // The matrix count comes from the factors: the pad half is not a matrix entry.
  const size_t kk = static_cast<size_t>(coeffs_) * coeffs_;
  const size_t vg = bands > 0 ? factors.size() / static_cast<size_t>(bands) : 0;
  PRT_ASSERT(half_matrices.size() == vg * kk + (vg * kk) % 2,
             "float16 glossy matrices [Vg, K, K], padded to whole uint pairs");
  bind_glossy(half_matrices.data(), half_matrices.size() * sizeof(uint16_t), vg, true, rows,
              factors, bands, source);
}

void MeshPass::bind_glossy(const void* matrices, size_t bytes, size_t count, bool f16,
                           const std::vector<int32_t>& rows, const std::vector<float>& factors,
                           int bands, const std::string& source) {
  PRT_ASSERT(coeffs_ > 0 && rows.size() == vertices_ && bands > 0 &&
                 factors.size() == count * static_cast<size_t>(bands),
             "glossy arrays consistent with the transfer (checked by glossy_arrays.h)");
  glossy_matrices_ = make_storage(matrices, bytes, "glossy transfer", source);
  glossy_rows_ = make_storage(rows.data(), rows.size() * sizeof(int32_t), "glossy rows", source);
  glossy_factors_ =
      make_storage(factors.data(), factors.size() * sizeof(float), "glossy factors", source);
  write_storage_buffer(device_, set_.set, 3, glossy_matrices_.handle());
  write_storage_buffer(device_, set_.set, 4, glossy_rows_.handle());
  write_storage_buffer(device_, set_.set, 5, glossy_factors_.handle());
  glossy_bands_ = bands;
  glossy_f16_ = f16;
  variants_[static_cast<int>(MeshShading::PrtGlossy)] = Variant{};
}

MeshPass::Variant MeshPass::build(MeshShading shading, bool lit) const {
  // The entry point is the variant; the defines only give the data's shape.
  ShaderDefines defines;
  if (shading == MeshShading::PrtGlossy) {
    defines.push_back({"PRT_GLOSSY_MAX_ORDER", std::to_string(std::max(glossy_bands_ - 1, 0))});
    if (glossy_f16_) defines.push_back({"PRT_GLOSSY_F16", "1"});
  }
  defines.push_back({"PRT_LIGHT_COEFFS", std::to_string(std::max(coeffs_, 1))});
  if (shading == MeshShading::Hybrid || shading == MeshShading::Lights)
    defines.push_back({"PRT_SHADOW_LIGHTS", std::to_string(shadow_lights_)});
  const bool lights = shading == MeshShading::Hybrid || shading == MeshShading::Lights;
  PRT_ASSERT(!lit || lights, "only the Hybrid and Lights variants have a lit pipeline");
  if (lit) defines.push_back({"PRT_SHADOW_LIT", "1"});
  PRT_ASSERT(!lights || lights_layout_, "Hybrid/Lights variant before attach_lights");
  const int shadow_attrs = lights ? shadow_lights_ : 0;  // one vec4 per light
  bool attrs = transfer_attributes_ > 0 &&
               (shading == MeshShading::Prt || shading == MeshShading::PrtGlossy ||
                shading == MeshShading::Hybrid);
  // The transfer attributes and the shadow ones must fit together (else T from storage).
  if (attrs && 2u + static_cast<uint32_t>(transfer_attributes_ + shadow_attrs) >
                   device_.limits().maxVertexInputAttributes)
    attrs = false;
  if (attrs) defines.push_back({"PRT_TRANSFER_ATTRIBUTES", std::to_string(transfer_attributes_)});
  const int shadow_location = 2 + (attrs ? transfer_attributes_ : 0);
  if (lights) defines.push_back({"PRT_SHADOW_LOCATION", std::to_string(shadow_location)});
  ShaderSource vs = load_shader_source(shaders_, entry_point(shading), defines);
  ShaderSource fs = load_shader_source(
      shaders_, lights && !lit ? "prt_mesh_hybrid.frag" : "prt_mesh.frag", defines);
  if (shading != MeshShading::Lambert && shading != MeshShading::Lights && !lit)
    warn_shader_todos(vs);
  ShaderModule vm = make_shader_module(device_, compile_glsl(vs, ShaderStage::Vertex));
  ShaderModule fm = make_shader_module(device_, compile_glsl(fs, ShaderStage::Fragment));
  GraphicsPipelineDesc d;
  d.render_pass = render_pass_;
  d.layout = lights ? lights_layout_.get() : layout_.get();
  d.vertex = vm.get();
  d.fragment = fm.get();
  d.vertex_strides = {sizeof(glm::vec3), sizeof(glm::vec3)};
  d.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT}, {1, 1, VK_FORMAT_R32G32B32_SFLOAT}};
  if (attrs) {
    d.vertex_strides.push_back(16u * static_cast<uint32_t>(transfer_attributes_));
    for (int i = 0; i < transfer_attributes_; ++i)
      d.attributes.push_back({2u + i, 2u, VK_FORMAT_R32G32B32A32_SFLOAT, 16u * i});
  }
  int shadow_binding = -1;
  if (shadow_attrs > 0) {  // ShadowPass::coords(): vec4 [V][4], slot j at 16 j
    shadow_binding = static_cast<int>(d.vertex_strides.size());
    d.vertex_strides.push_back(64u);
    // The lit pipeline reads none of them (the binding stays, so that both pipelines of a
    // split draw share the vertex buffers bound).
    for (int j = 0; j < (lit ? 0 : shadow_attrs); ++j)
      d.attributes.push_back({static_cast<uint32_t>(shadow_location + j),
                              static_cast<uint32_t>(shadow_binding), VK_FORMAT_R32G32B32A32_SFLOAT,
                              16u * j});
  }
  d.depth_test = true;
  Variant v;
  v.transfer_attributes = attrs ? transfer_attributes_ : 0;
  v.pipeline = make_graphics_pipeline(device_, d);
  v.coeffs = coeffs_;
  v.shadow_lights = shadow_lights_;
  v.shadow_binding = shadow_binding;
  v.files = vs.disk_files;  // the lesson's files read from disk; embedded ones never change
  v.files.insert(v.files.end(), fs.disk_files.begin(), fs.disk_files.end());
  for (const auto& f : v.files) v.mtimes.push_back(file_mtime_ns(f));
  return v;
}

bool MeshPass::shaders_changed() const {
  for (const auto& v : variants_)
    for (size_t i = 0; i < v.files.size(); ++i)
      if (file_mtime_ns(v.files[i]) != v.mtimes[i]) return true;
  return false;
}

void MeshPass::invalidate_pipelines() {
  for (auto& v : variants_) v = Variant{};
}

bool MeshPass::stale(const Variant& v) const { return !v.pipeline || v.coeffs != coeffs_; }

MeshPass::Variant& MeshPass::variant(MeshShading shading, bool lit) {
  const int k = std::clamp(shadow_lights_, 0, 4) + (lit ? 10 : 0);
  if (shading == MeshShading::Hybrid) return variants_[kMeshShadings + k];
  if (shading == MeshShading::Lights) return variants_[kMeshShadings + 5 + k];
  return variants_[static_cast<int>(shading)];
}

void MeshPass::prepare(MeshShading shading) {
  Variant& v = variant(shading);
  if (stale(v)) v = build(shading);
  if (shading == MeshShading::Hybrid || shading == MeshShading::Lights) {
    Variant& l = variant(shading, true);
    if (stale(l)) l = build(shading, true);
  }
}

void MeshPass::draw(VkCommandBuffer cmd, MeshShading shading, const MeshDrawParams& p) {
  PRT_ASSERT(index_count_ > 0, "MeshPass::draw before set_mesh");
  const bool lights = shading == MeshShading::Hybrid || shading == MeshShading::Lights;
  if (shading != MeshShading::Lambert && shading != MeshShading::Lights)
    PRT_ASSERT(coeffs_ > 0, "PRT draw before set_transfer");
  if (lights) PRT_ASSERT(p.lights != VK_NULL_HANDLE, "Hybrid/Lights draw without the lights set");
  if (shading == MeshShading::PrtDifference)
    PRT_ASSERT(has_reference_, "difference view without a reference transfer");
  if (shading == MeshShading::PrtGlossy) PRT_ASSERT(has_glossy(), "glossy draw before set_glossy");
  Variant& v = variant(shading);
  if (stale(v)) v = build(shading);
  const bool split = lights && p.split_indices != VK_NULL_HANDLE;
  Variant* lit = split && p.split_lit ? &variant(shading, true) : nullptr;
  if (lit && stale(*lit)) *lit = build(shading, true);

  MeshPushConstants pc{};
  std::memcpy(pc.view_proj, glm::value_ptr(p.view_proj), sizeof pc.view_proj);
  pc.lambert_dir[0] = p.lambert_dir.x;
  pc.lambert_dir[1] = p.lambert_dir.y;
  pc.lambert_dir[2] = p.lambert_dir.z;
  pc.lambert_dir[3] = p.lambert_radiance;
  pc.stride = static_cast<uint32_t>(std::max(coeffs_, 1));
  pc.coeffs = static_cast<uint32_t>(std::min(std::max(p.coeffs, 0), coeffs_));
  pc.scale = p.scale;
  pc.eye[0] = p.eye.x;
  pc.eye[1] = p.eye.y;
  pc.eye[2] = p.eye.z;

  VkPipelineLayout layout = lights ? lights_layout_.get() : layout_.get();
  VkDescriptorSet sets[2] = {set_.set, p.lights};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, v.pipeline.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, lights ? 2 : 1, sets, 0,
                          nullptr);
  vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                     sizeof pc, &pc);
  VkBuffer vbs[3] = {positions_.handle(), normals_.handle(), transfer_attr_.handle()};
  VkDeviceSize offsets[3] = {0, 0, 0};
  vkCmdBindVertexBuffers(cmd, 0, v.transfer_attributes > 0 ? 3 : 2, vbs, offsets);
  if (v.shadow_binding >= 0) {
    PRT_ASSERT(p.shadow_coords != VK_NULL_HANDLE, "Hybrid/Lights draw without shadow coordinates");
    vkCmdBindVertexBuffers(cmd, static_cast<uint32_t>(v.shadow_binding), 1, &p.shadow_coords,
                           offsets);
  }
  if (!split) {
    vkCmdBindIndexBuffer(cmd, indices_.handle(), 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, index_count_, 1, 0, 0, 0);
    return;
  }
  // The triangles ShadowPass split (shadow_pass.h): list 0 with the taps, list 1 lit per
  // vertex. Both pipelines share the layout, the sets, the push constants and the vertex
  // bindings (the lit one reads a subset of the same attributes).
  PRT_ASSERT(!lit || (lit->shadow_binding == v.shadow_binding &&
                      lit->transfer_attributes == v.transfer_attributes),
             "lit pipeline with other vertex bindings");
  vkCmdBindIndexBuffer(cmd, p.split_indices, 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexedIndirect(cmd, p.split_draws, p.split_draws_offset, 1,
                           sizeof(VkDrawIndexedIndirectCommand));
  if (lit) vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, lit->pipeline.get());
  vkCmdDrawIndexedIndirect(cmd, p.split_draws,
                           p.split_draws_offset + sizeof(VkDrawIndexedIndirectCommand), 1,
                           sizeof(VkDrawIndexedIndirectCommand));
}

}  // namespace prt::vk
