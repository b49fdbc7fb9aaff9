#include "apps/viewer/swapchain.h"

#include <algorithm>

#include "render/vk_check.h"
#include "render/vk_pipeline.h"

namespace prt::vk {

Swapchain::Swapchain(const Device& device, VkSurfaceKHR surface, VkExtent2D wanted)
    : device_(device) {
  VkSurfaceCapabilitiesKHR caps;
  PRT_VK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(device.physical(), surface, &caps));
  uint32_t n = 0;
  PRT_VK(vkGetPhysicalDeviceSurfaceFormatsKHR(device.physical(), surface, &n, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(n);
  PRT_VK(vkGetPhysicalDeviceSurfaceFormatsKHR(device.physical(), surface, &n, formats.data()));
  VkSurfaceFormatKHR chosen = formats.at(0);
  for (const auto& f : formats)
    if (f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) {
      chosen = f;
      srgb_ = true;
      break;
    }
  format_ = chosen.format;
  extent_ = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : wanted;
  extent_.width = std::clamp(extent_.width, caps.minImageExtent.width, caps.maxImageExtent.width);
  extent_.height =
      std::clamp(extent_.height, caps.minImageExtent.height, caps.maxImageExtent.height);
  uint32_t count = std::max(caps.minImageCount, 2u);
  if (caps.maxImageCount) count = std::min(count, caps.maxImageCount);

  VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  ci.surface = surface;
  ci.minImageCount = count;
  ci.imageFormat = chosen.format;
  ci.imageColorSpace = chosen.colorSpace;
  ci.imageExtent = extent_;
  ci.imageArrayLayers = 1;
  ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  ci.preTransform = caps.currentTransform;
  ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  ci.presentMode = VK_PRESENT_MODE_FIFO_KHR;
  ci.clipped = VK_TRUE;
  PRT_VK(vkCreateSwapchainKHR(device.handle(), &ci, nullptr, &swapchain_));
  PRT_VK(vkGetSwapchainImagesKHR(device.handle(), swapchain_, &n, nullptr));
  images_.resize(n);
  PRT_VK(vkGetSwapchainImagesKHR(device.handle(), swapchain_, &n, images_.data()));

  depth_ = Image(device, extent_.width, extent_.height, VK_FORMAT_D32_SFLOAT,
                 VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);

  // The clears wait for the acquired image (the acquire semaphore is waited on at colour
  // output) and for the previous frame's depth writes; presentation orders itself by semaphore.
  render_pass_ = make_render_pass(
      device, format_, VK_FORMAT_D32_SFLOAT, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
      {VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
       VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT});

  for (VkImage img : images_) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = img;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format_;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView v = VK_NULL_HANDLE;
    PRT_VK(vkCreateImageView(device.handle(), &vi, nullptr, &v));
    views_.emplace_back(device.handle(), v);
    VkImageView fb_views[2] = {v, depth_.view()};
    VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fi.renderPass = render_pass_.get();
    fi.attachmentCount = 2;
    fi.pAttachments = fb_views;
    fi.width = extent_.width;
    fi.height = extent_.height;
    fi.layers = 1;
    VkFramebuffer fb = VK_NULL_HANDLE;
    PRT_VK(vkCreateFramebuffer(device.handle(), &fi, nullptr, &fb));
    framebuffers_.emplace_back(device.handle(), fb);
  }
}

Swapchain::~Swapchain() {
  framebuffers_.clear();
  views_.clear();
  if (swapchain_) vkDestroySwapchainKHR(device_.handle(), swapchain_, nullptr);
}

bool submit_and_present(const Device& device, const vk::Swapchain& swapchain, VkCommandBuffer cmd,
                        uint32_t index, VkSemaphore acquired, VkSemaphore rendered, VkFence fence) {
  VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.waitSemaphoreCount = 1;
  si.pWaitSemaphores = &acquired;
  si.pWaitDstStageMask = &wait_stage;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  si.signalSemaphoreCount = 1;
  si.pSignalSemaphores = &rendered;
  PRT_VK(vkQueueSubmit(device.queue(), 1, &si, fence));
  VkSwapchainKHR sw = swapchain.handle();
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &rendered;
  pi.swapchainCount = 1;
  pi.pSwapchains = &sw;
  pi.pImageIndices = &index;
  const VkResult pres = vkQueuePresentKHR(device.queue(), &pi);
  if (pres != VK_SUBOPTIMAL_KHR && pres != VK_ERROR_OUT_OF_DATE_KHR) PRT_VK(pres);
  return pres != VK_ERROR_OUT_OF_DATE_KHR;
}

}  // namespace prt::vk
