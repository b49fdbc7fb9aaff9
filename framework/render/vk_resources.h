// prtlab/render/vk_resources.h — move-only owners of Vulkan objects, and buffers/images with
// their memory.
//
// Owned<T, destroy> holds one handle created from a VkDevice and destroys it with it; the
// aliases below (Pipeline, RenderPass, Fence, ...) are all the renderer needs. Buffer and Image
// own their VkDeviceMemory too (one allocation each: the renderer creates a handful of them,
// so a sub-allocator would be noise). Host-visible buffers are mapped for their whole life and
// created HOST_COHERENT, so no flush/invalidate calls are needed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include <vulkan/vulkan.h>

#include "render/vk_context.h"

namespace prt::vk {

template <typename T, void (*Destroy)(VkDevice, T, const VkAllocationCallbacks*)>
class Owned {
 public:
  Owned() = default;
  Owned(VkDevice device, T handle) : device_(device), handle_(handle) {}
  ~Owned() { reset(); }
  Owned(Owned&& o) noexcept : device_(o.device_), handle_(std::exchange(o.handle_, T{})) {}
  Owned& operator=(Owned&& o) noexcept {
    if (this != &o) {
      reset();
      device_ = o.device_;
      handle_ = std::exchange(o.handle_, T{});
    }
    return *this;
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;

  T get() const { return handle_; }
  explicit operator bool() const { return handle_ != T{}; }
  void reset() {
    if (handle_ != T{}) Destroy(device_, handle_, nullptr);
    handle_ = T{};
  }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  T handle_{};
};

using RenderPass = Owned<VkRenderPass, vkDestroyRenderPass>;
using Framebuffer = Owned<VkFramebuffer, vkDestroyFramebuffer>;
using ShaderModule = Owned<VkShaderModule, vkDestroyShaderModule>;
using PipelineLayout = Owned<VkPipelineLayout, vkDestroyPipelineLayout>;
using Pipeline = Owned<VkPipeline, vkDestroyPipeline>;
using DescriptorSetLayout = Owned<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout>;
using DescriptorPool = Owned<VkDescriptorPool, vkDestroyDescriptorPool>;
using Sampler = Owned<VkSampler, vkDestroySampler>;
using ImageView = Owned<VkImageView, vkDestroyImageView>;
using Fence = Owned<VkFence, vkDestroyFence>;
using Semaphore = Owned<VkSemaphore, vkDestroySemaphore>;
using CommandPoolHandle = Owned<VkCommandPool, vkDestroyCommandPool>;

Fence make_fence(const Device& device, bool signaled);
Semaphore make_semaphore(const Device& device);

/// A buffer with its own memory. host_visible: HOST_VISIBLE|HOST_COHERENT and mapped;
/// otherwise DEVICE_LOCAL (fill it with upload_buffer()).
class Buffer {
 public:
  Buffer() = default;
  Buffer(const Device& device, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible);
  ~Buffer();
  Buffer(Buffer&& o) noexcept;
  Buffer& operator=(Buffer&& o) noexcept;
  Buffer(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return mapped_; }  ///< nullptr unless host_visible

 private:
  void release();
  VkDevice device_ = VK_NULL_HANDLE;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
};

/// A 2D image (layers = 1) or a cube (layers = 6, cube = true), device-local, with a view
/// covering all layers (VK_IMAGE_VIEW_TYPE_CUBE for a cube).
class Image {
 public:
  Image() = default;
  Image(const Device& device, uint32_t width, uint32_t height, VkFormat format,
        VkImageUsageFlags usage, VkImageAspectFlags aspect, bool cube = false);
  ~Image();
  Image(Image&& o) noexcept;
  Image& operator=(Image&& o) noexcept;
  Image(const Image&) = delete;

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  uint32_t layers() const { return layers_; }
  VkFormat format() const { return format_; }

 private:
  void release();
  VkDevice device_ = VK_NULL_HANDLE;
  VkImage image_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  uint32_t width_ = 0, height_ = 0, layers_ = 1;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
};

/// A command pool on the device's queue family, with a blocking one-shot submit.
class CommandPool {
 public:
  explicit CommandPool(const Device& device);
  VkCommandPool handle() const { return pool_.get(); }
  VkCommandBuffer allocate() const;
  /// Record with `record`, submit, wait on a fence; the command buffer is freed afterwards.
  /// The wait is bounded (render/gpu_wait.h): past it the process ends, printing
  /// `hang_note` (which shaders the commands run).
  void submit_and_wait(const std::function<void(VkCommandBuffer)>& record,
                       const std::string& hang_note = {}) const;

 private:
  const Device* device_;
  CommandPoolHandle pool_;
};

/// Copy bytes into a device-local buffer through a temporary staging buffer.
void upload_buffer(const Device& device, const CommandPool& pool, const Buffer& dst,
                   const void* data, size_t bytes);

/// A whole-image layout transition with conservative ALL_COMMANDS stage masks (setup code only).
void transition_image(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                      uint32_t layers, VkImageLayout from, VkImageLayout to);

}  // namespace prt::vk
