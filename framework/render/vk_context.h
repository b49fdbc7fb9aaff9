// prtlab/render/vk_context.h — the Vulkan instance, the chosen GPU and its logical device.
//
// Instance: one VkInstance; with validate = true it enables VK_LAYER_KHRONOS_validation and a
//   debug messenger that records every WARNING or ERROR message. check_validation() then throws
//   VulkanError listing them: under --validate *any* validation message fails the run (exit 3),
//   so a test that passes is validation-clean, not "clean except for what scrolled by".
// Physical device: PRTLAB_VK_DEVICE=<substring> picks the first device whose name contains it
//   (case-insensitive); otherwise a discrete GPU, else integrated, else virtual, else a CPU
//   device (Mesa lavapipe "llvmpipe" — what CI and the autograder use).
// Device: one graphics queue (that can also present, when a surface is given).
// Move-only RAII, as in Khronos Vulkan-Samples; destruction order is the reverse of creation.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace prt::vk {

struct InstanceOptions {
  bool validate = false;
  std::vector<const char*> extensions;  ///< e.g. the surface extensions GLFW asks for
};

class Instance {
 public:
  explicit Instance(const InstanceOptions& opts);
  ~Instance();
  Instance(Instance&&) noexcept;
  Instance& operator=(Instance&&) = delete;
  Instance(const Instance&) = delete;

  VkInstance handle() const { return instance_; }
  bool validating() const { return log_ != nullptr; }
  /// Under validation: throws VulkanError with every message recorded since the last call.
  void check_validation(const char* when) const;

  /// The messages a callback recorded (shared with the C callback, hence heap-allocated).
  struct MessageLog {
    std::vector<std::string> messages;
  };

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  std::unique_ptr<MessageLog> log_;
};

/// What the selection looked at, for `--verbose` style printing and errors.
struct PhysicalDeviceChoice {
  VkPhysicalDevice device = VK_NULL_HANDLE;
  uint32_t queue_family = 0;
  VkPhysicalDeviceProperties properties{};
  VkPhysicalDeviceMemoryProperties memory{};
};

/// See the header comment for the order. surface (optional): the queue must present to it.
/// Throws VulkanError naming the devices seen when none fits or PRTLAB_VK_DEVICE matches none.
PhysicalDeviceChoice select_physical_device(VkInstance instance,
                                            VkSurfaceKHR surface = VK_NULL_HANDLE);

class Device {
 public:
  Device(const PhysicalDeviceChoice& choice, const std::vector<const char*>& extensions);
  ~Device();
  Device(Device&&) noexcept;
  Device& operator=(Device&&) = delete;
  Device(const Device&) = delete;

  VkDevice handle() const { return device_; }
  VkPhysicalDevice physical() const { return choice_.device; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return choice_.queue_family; }
  const VkPhysicalDeviceProperties& properties() const { return choice_.properties; }
  const VkPhysicalDeviceLimits& limits() const { return choice_.properties.limits; }
  /// A memory type allowed by type_bits with all of the flags; throws VulkanError otherwise.
  uint32_t memory_type(uint32_t type_bits, VkMemoryPropertyFlags flags) const;

 private:
  PhysicalDeviceChoice choice_;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
};

/// Instance + device without a surface: what the headless renderer needs (and nothing else:
/// passes own the rest). The viewer builds Instance, surface and Device itself.
/// PRTLAB_VK_VALIDATE=1 in the environment also turns validation on.
struct HeadlessContext {
  Instance instance;
  Device device;
  explicit HeadlessContext(bool validate);
};

}  // namespace prt::vk
