// prtlab/apps/viewer/swapchain.h — the window's swapchain: what the viewer adds to the headless
// renderer (render/renderer.h draws offscreen; here the same passes draw into these images).
//
// Format: B8G8R8A8_SRGB (or R8G8B8A8_SRGB) when offered, so the shader's linear output
// (radiance · 2^exposure) is clamped and sRGB-encoded by the hardware — the same display
// transform as image/tonemap.h, without a tone-mapping pass. Present mode FIFO (always
// available; vsync). Images carry TRANSFER_SRC usage for screenshots.
#pragma once

#include <vector>

#include <vulkan/vulkan.h>

#include "render/vk_resources.h"

namespace prt::vk {

class Swapchain {
 public:
  Swapchain(const Device& device, VkSurfaceKHR surface, VkExtent2D wanted);
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  VkSwapchainKHR handle() const { return swapchain_; }
  VkFormat format() const { return format_; }
  bool srgb() const { return srgb_; }
  VkExtent2D extent() const { return extent_; }
  VkRenderPass render_pass() const { return render_pass_.get(); }
  size_t image_count() const { return images_.size(); }
  VkImage image(size_t i) const { return images_[i]; }
  VkFramebuffer framebuffer(size_t i) const { return framebuffers_[i].get(); }

 private:
  const Device& device_;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  bool srgb_ = false;
  VkExtent2D extent_{};
  std::vector<VkImage> images_;
  std::vector<ImageView> views_;
  Image depth_;
  RenderPass render_pass_;
  std::vector<Framebuffer> framebuffers_;
};

/// Submits cmd after `acquired`, signalling `rendered` and `fence`, and presents image index of
/// swapchain. Returns false when the swapchain is out of date (recreate it).
bool submit_and_present(const Device& device, const Swapchain& swapchain, VkCommandBuffer cmd,
                        uint32_t index, VkSemaphore acquired, VkSemaphore rendered, VkFence fence);

}  // namespace prt::vk
