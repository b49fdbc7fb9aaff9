#include "render/renderer.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "render/camera.h"
#include "render/mesh_pass.h"
#include "render/shadow_pass.h"
#include "render/sky_pass.h"
#include "render/vk_check.h"
#include "render/vk_pipeline.h"
#include "sh/sh.h"

namespace prt {
namespace {

constexpr VkFormat kColorFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

/// The readback copy waits for the colour writes (`then`), and the next frame's clears wait for
/// the previous frame's copy and depth writes (`wait_for`): one target serves frame after frame.
vk::RenderPass make_offscreen_render_pass(const vk::Device& device) {
  return vk::make_render_pass(
      device, kColorFormat, kDepthFormat, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
      {VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
       VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT},
      {VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT});
}

/// Colour + depth attachments, framebuffer and readback buffer of one size.
struct Target {
  int width = 0, height = 0;
  vk::Image color, depth;
  vk::Framebuffer framebuffer;
  vk::Buffer readback;
};

}  // namespace

struct HeadlessRenderer::Impl {
  vk::HeadlessContext ctx;
  vk::CommandPool pool;
  vk::RenderPass render_pass;
  vk::MeshPass mesh_pass;
  vk::SkyPass sky_pass;
  vk::ShadowPass shadow_pass;
  std::optional<Target> target;
  PrtArrays prt;
  PrtArrays residual;  ///< the hybrid's residual SH as a PrtArrays (light only; set_lights)
  std::vector<ExtractedLight> lights;
  bool has_mesh = false, has_prt = false, has_lights = false;
  size_t mesh_vertices = 0;
  double scene_radius = 1.0;
  Bounds bounds;
  /// What the light uniform holds: the rotation, and whether it is the residual's SH.
  std::optional<std::pair<glm::dmat3, bool>> uploaded_light;
  std::optional<glm::dmat3> uploaded_lights;  ///< the rotation of the shadow pass's lights
  int active_lights = 0;                      ///< the frame's k (FrameSettings::lights)
  LightRotation rotate_light;

  explicit Impl(const RendererOptions& o)
      : ctx(o.validate),
        pool(ctx.device),
        render_pass(make_offscreen_render_pass(ctx.device)),
        mesh_pass(ctx.device, pool, render_pass.get(), o.shaders),
        sky_pass(ctx.device, pool, render_pass.get(), o.shaders),
        shadow_pass(ctx.device, pool, o.shaders),
        rotate_light(o.rotate_light) {
    mesh_pass.attach_lights(shadow_pass.set_layout());
    ctx.instance.check_validation("while setting up the renderer");
  }

  void ensure_target(int w, int h) {
    if (target && target->width == w && target->height == h) return;
    if (w <= 0 || h <= 0 || w > 16384 || h > 16384)
      throw InputError(
          "--width/--height", "",
          "image size " + std::to_string(w) + "x" + std::to_string(h) + " not in 1..16384");
    vkDeviceWaitIdle(ctx.device.handle());
    Target t;
    t.width = w;
    t.height = h;
    t.color = vk::Image(ctx.device, w, h, kColorFormat,
                        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                        VK_IMAGE_ASPECT_COLOR_BIT);
    t.depth = vk::Image(ctx.device, w, h, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                        VK_IMAGE_ASPECT_DEPTH_BIT);
    VkImageView views[2] = {t.color.view(), t.depth.view()};
    VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fi.renderPass = render_pass.get();
    fi.attachmentCount = 2;
    fi.pAttachments = views;
    fi.width = static_cast<uint32_t>(w);
    fi.height = static_cast<uint32_t>(h);
    fi.layers = 1;
    VkFramebuffer fb = VK_NULL_HANDLE;
    PRT_VK(vkCreateFramebuffer(ctx.device.handle(), &fi, nullptr, &fb));
    t.framebuffer = vk::Framebuffer(ctx.device.handle(), fb);
    t.readback = vk::Buffer(ctx.device, static_cast<VkDeviceSize>(w) * h * 16,
                            VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
    target = std::move(t);
  }

  int coeffs_for(const FrameSettings& f) const {
    if (f.order < 0) return prt.coeffs;
    const int k = sh_count(f.order);  // f.order ≤ 100 (cmd_render) or the data's order (viewer)
    if (k > prt.coeffs)
      throw InputError("--order", "",
                       "order " + std::to_string(f.order) + " needs " + std::to_string(k) +
                           " coefficients but " + prt.light_file + " has " +
                           std::to_string(prt.coeffs) + " (order " +
                           std::to_string(sh_order_of(static_cast<size_t>(prt.coeffs))) + ")");
    return k;
  }

  static bool uses_lights(const FrameSettings& f) {
    return !f.background_only && (f.shading == Shading::Hybrid || f.shading == Shading::Lights);
  }

  /// Record the frame into cmd; with_readback adds the copy into target->readback.
  void record(VkCommandBuffer cmd, const FrameSettings& f, bool with_readback) {
    const Target& t = *target;
    if (uses_lights(f)) shadow_pass.record(cmd, mesh_pass, active_lights, f.redraw_shadow_maps);
    VkClearValue clears[2]{};
    clears[1].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    bi.renderPass = render_pass.get();
    bi.framebuffer = t.framebuffer.get();
    bi.renderArea = {{0, 0}, {static_cast<uint32_t>(t.width), static_cast<uint32_t>(t.height)}};
    bi.clearValueCount = 2;
    bi.pClearValues = clears;
    vkCmdBeginRenderPass(cmd, &bi, VK_SUBPASS_CONTENTS_INLINE);
    VkViewport vp{0, 0, static_cast<float>(t.width), static_cast<float>(t.height), 0, 1};
    VkRect2D sc{{0, 0}, {static_cast<uint32_t>(t.width), static_cast<uint32_t>(t.height)}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);

    vk::SkyDrawParams sky;
    sky.ray_from_ndc = camera_ray_from_ndc(f.camera, t.width, t.height);
    sky.env_from_world = glm::mat3(glm::transpose(f.light_rotation));
    sky_pass.draw(cmd, sky);
    if (!f.background_only) {
      vk::MeshDrawParams m;
      CameraClip clip = camera_clip_for(f.camera, scene_radius);
      m.view_proj = camera_projection(f.camera, t.width, t.height, clip) * camera_view(f.camera);
      m.coeffs = f.shading == Shading::Prt || f.shading == Shading::Hybrid ? coeffs_for(f) : 0;
      m.lambert_dir = glm::vec3(glm::normalize(f.lambert_dir));
      m.eye = glm::vec3(f.camera.eye);
      shadow_pass.draw_params(active_lights, m);
      m.split_lit = !f.taps_everywhere;
      mesh_pass.draw(cmd, mesh_shading(f), m);
    }
    vkCmdEndRenderPass(cmd);
    if (!with_readback) return;
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {static_cast<uint32_t>(t.width), static_cast<uint32_t>(t.height), 1};
    vkCmdCopyImageToBuffer(cmd, t.color.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           t.readback.handle(), 1, &region);
    VkBufferMemoryBarrier b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
    b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.buffer = t.readback.handle();
    b.size = VK_WHOLE_SIZE;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0,
                         nullptr, 1, &b, 0, nullptr);
  }

  vk::MeshShading mesh_shading(const FrameSettings& f) const {
    switch (f.shading) {
      case Shading::Prt:
        return mesh_pass.has_glossy() ? vk::MeshShading::PrtGlossy : vk::MeshShading::Prt;
      case Shading::Lambert:
        return vk::MeshShading::Lambert;
      case Shading::Hybrid:  // glossy vertices shade diffuse here (docs/hybrid.md)
        // No light: PRT of the residual, which the Prt variant draws at PRT's cost.
        return active_lights == 0 ? vk::MeshShading::Prt : vk::MeshShading::Hybrid;
      case Shading::Lights:
        return vk::MeshShading::Lights;
    }
    return vk::MeshShading::Prt;
  }

  void prepare(const FrameSettings& f) {
    if (!sky_pass.has_envmap()) throw std::logic_error("HeadlessRenderer: set_envmap first");
    if (!f.background_only) {
      if (!has_mesh) throw std::logic_error("HeadlessRenderer: set_mesh first");
      if (f.shading != Shading::Lambert && !has_prt)
        throw std::logic_error("HeadlessRenderer: set_prt first");
      if (uses_lights(f) && !has_lights)
        throw std::logic_error("HeadlessRenderer: set_lights first");
      if (f.shading == Shading::Prt || f.shading == Shading::Hybrid) {
        coeffs_for(f);
        const bool res = f.shading == Shading::Hybrid;
        const std::pair<glm::dmat3, bool> key{f.light_rotation, res};
        if (!uploaded_light || *uploaded_light != key) {
          mesh_pass.set_light(
              rotated_light_f32(res ? residual : prt, f.light_rotation, rotate_light));
          uploaded_light = key;
        }
      }
      if (uses_lights(f)) {
        const int n = static_cast<int>(lights.size());
        const int k = f.lights < 0 ? n : f.lights;
        if (k > n)
          throw InputError("--lights", "",
                           std::to_string(k) + " lights asked for but " + residual.light_file +
                               " has " + std::to_string(n));
        if (!uploaded_lights || *uploaded_lights != f.light_rotation) {  // all n, drawn as used
          std::vector<vk::ShadowLight> sl;
          for (const ExtractedLight& l : rotate_lights(lights, f.light_rotation))
            sl.push_back({l.direction, l.power, l.solid_angle});
          vkDeviceWaitIdle(ctx.device.handle());
          shadow_pass.set_lights(sl);
          uploaded_lights = f.light_rotation;
        }
        active_lights = k;
        mesh_pass.set_shadow_lights(k);
      }
      mesh_pass.prepare(mesh_shading(f));
    }
    ensure_target(f.width, f.height);
  }
};

HeadlessRenderer::HeadlessRenderer(const RendererOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}

HeadlessRenderer::~HeadlessRenderer() = default;

std::array<size_t, 2> HeadlessRenderer::hybrid_split() const {
  return impl_->shadow_pass.split_triangles(impl_->active_lights);
}

std::string HeadlessRenderer::device_name() const {
  return impl_->ctx.device.properties().deviceName;
}

void HeadlessRenderer::set_mesh(const Mesh& mesh) {
  vkDeviceWaitIdle(impl_->ctx.device.handle());
  impl_->mesh_pass.set_mesh(mesh);
  impl_->has_mesh = true;
  impl_->has_prt = false;
  impl_->has_lights = false;
  impl_->mesh_vertices = mesh.vertex_count();
  Bounds b = mesh.bounds();
  impl_->bounds = b;
  impl_->scene_radius = std::max(0.5 * b.diagonal(), 1e-3);
}

void HeadlessRenderer::set_envmap(const EnvMap& env) {
  vkDeviceWaitIdle(impl_->ctx.device.handle());
  impl_->sky_pass.set_envmap(env);
  impl_->ctx.instance.check_validation("while uploading the envmap");
}

void HeadlessRenderer::set_prt(const PrtArrays& prt) {
  if (!impl_->has_mesh) throw std::logic_error("HeadlessRenderer: set_mesh before set_prt");
  validate_prt_arrays(prt, impl_->mesh_vertices);
  vkDeviceWaitIdle(impl_->ctx.device.handle());
  impl_->prt = prt;
  impl_->mesh_pass.set_transfer(prt.transfer, prt.coeffs, prt.transfer_file);
  impl_->uploaded_light.reset();
  impl_->has_prt = true;
  impl_->has_lights = false;
}

void HeadlessRenderer::set_lights(const std::vector<ExtractedLight>& lights,
                                  const std::vector<double>& residual_light,
                                  const std::vector<double>& albedo, const std::string& source) {
  Impl& m = *impl_;
  if (!m.has_prt) throw std::logic_error("HeadlessRenderer: set_prt before set_lights");
  if (lights.size() > static_cast<size_t>(vk::kMaxShadowLights))
    throw InputError(source, "shape",
                     std::to_string(lights.size()) + " lights; the renderer takes at most " +
                         std::to_string(vk::kMaxShadowLights));
  if (residual_light.size() != static_cast<size_t>(m.prt.coeffs) * 3)
    throw InputError(source, "shape",
                     "the residual light has " + std::to_string(residual_light.size() / 3) +
                         " coefficients but " + m.prt.light_file + " has " +
                         std::to_string(m.prt.coeffs) + "; re-run prtlab precompute");
  if (albedo.size() != m.mesh_vertices)
    throw InputError(source, "shape",
                     std::to_string(albedo.size()) + " albedos for " +
                         std::to_string(m.mesh_vertices) + " vertices");
  vkDeviceWaitIdle(m.ctx.device.handle());
  m.residual = PrtArrays{};
  m.residual.light = residual_light;
  m.residual.coeffs = m.prt.coeffs;
  m.residual.light_file = source;
  m.lights = lights;
  m.shadow_pass.set_mesh(m.bounds.lo, m.bounds.hi, std::vector<float>(albedo.begin(), albedo.end()),
                         m.mesh_pass);
  m.uploaded_light.reset();
  m.uploaded_lights.reset();
  m.has_lights = true;
}

bool HeadlessRenderer::has_lights() const { return impl_->has_lights; }

void HeadlessRenderer::set_glossy(const std::vector<float>& matrices,
                                  const std::vector<int32_t>& rows,
                                  const std::vector<float>& factors, int bands,
                                  const std::string& source) {
  if (!impl_->has_prt) throw std::logic_error("HeadlessRenderer: set_prt before set_glossy");
  vkDeviceWaitIdle(impl_->ctx.device.handle());
  impl_->mesh_pass.set_glossy(matrices, rows, factors, bands, source);
}

void HeadlessRenderer::set_glossy_f16(const std::vector<uint16_t>& half_matrices,
                                      const std::vector<int32_t>& rows,
                                      const std::vector<float>& factors, int bands,
                                      const std::string& source) {
  if (!impl_->has_prt) throw std::logic_error("HeadlessRenderer: set_prt before set_glossy");
  vkDeviceWaitIdle(impl_->ctx.device.handle());
  impl_->mesh_pass.set_glossy_f16(half_matrices, rows, factors, bands, source);
}

Image HeadlessRenderer::render(const FrameSettings& f) {
  Impl& m = *impl_;
  m.prepare(f);
  m.pool.submit_and_wait([&](VkCommandBuffer cmd) { m.record(cmd, f, true); },
                         m.mesh_pass.hang_note());
  m.ctx.instance.check_validation("while rendering");
  const Target& t = *m.target;
  Image img(t.width, t.height);
  const float* src = static_cast<const float*>(t.readback.mapped());
  for (size_t i = 0; i < img.pixel_count(); ++i) {
    img.rgb[i * 3 + 0] = src[i * 4 + 0];
    img.rgb[i * 3 + 1] = src[i * 4 + 1];
    img.rgb[i * 3 + 2] = src[i * 4 + 2];
  }
  return img;
}

double HeadlessRenderer::time_frames(const FrameSettings& f, int frames, bool warm_up) {
  Impl& m = *impl_;
  m.prepare(f);
  const std::string note = m.mesh_pass.hang_note();
  if (warm_up) m.pool.submit_and_wait([&](VkCommandBuffer cmd) { m.record(cmd, f, false); }, note);
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i)
    m.pool.submit_and_wait([&](VkCommandBuffer cmd) { m.record(cmd, f, false); }, note);
  auto t1 = std::chrono::steady_clock::now();
  m.ctx.instance.check_validation("while benchmarking");
  return std::chrono::duration<double, std::milli>(t1 - t0).count() / std::max(frames, 1);
}

}  // namespace prt
