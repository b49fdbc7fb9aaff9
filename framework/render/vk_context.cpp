#include "render/vk_context.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "render/vk_check.h"

namespace prt::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL on_debug_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                VkDebugUtilsMessageTypeFlagsEXT,
                                                const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                void* user) {
  // Never throw through the C callback: record, print, and let check_validation() throw.
  auto* log = static_cast<Instance::MessageLog*>(user);
  const char* level =
      (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning";
  std::string msg = std::string("validation ") + level + ": " +
                    (data && data->pMessage ? data->pMessage : "(no message)");
  std::fprintf(stderr, "prtlab: %s\n", msg.c_str());
  log->messages.push_back(std::move(msg));
  return VK_FALSE;
}

bool has_layer(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  for (const auto& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

int type_rank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 3;
    default:
      return 4;
  }
}

}  // namespace

Instance::Instance(const InstanceOptions& opts) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "prtlab";
  app.apiVersion = VK_API_VERSION_1_2;
  std::vector<const char*> exts = opts.extensions;
  std::vector<const char*> layers;
  if (opts.validate) {
    if (!has_layer(kValidationLayer))
      throw VulkanError(std::string("--validate: ") + kValidationLayer +
                        " is not installed (Debian: apt install vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    log_ = std::make_unique<MessageLog>();
  }
  VkDebugUtilsMessengerCreateInfoEXT dbg{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  dbg.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  dbg.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  dbg.pfnUserCallback = on_debug_message;
  dbg.pUserData = log_.get();

  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  ci.enabledExtensionCount = static_cast<uint32_t>(exts.size());
  ci.ppEnabledExtensionNames = exts.data();
  ci.enabledLayerCount = static_cast<uint32_t>(layers.size());
  ci.ppEnabledLayerNames = layers.data();
  if (opts.validate) ci.pNext = &dbg;  // also catches messages from vkCreate/DestroyInstance
  PRT_VK(vkCreateInstance(&ci, nullptr, &instance_));
  if (opts.validate) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) throw VulkanError("vkCreateDebugUtilsMessengerEXT not available");
    PRT_VK(create(instance_, &dbg, nullptr, &messenger_));
  }
}

Instance::~Instance() {
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

Instance::Instance(Instance&& o) noexcept
    : instance_(o.instance_), messenger_(o.messenger_), log_(std::move(o.log_)) {
  o.instance_ = VK_NULL_HANDLE;
  o.messenger_ = VK_NULL_HANDLE;
}

void Instance::check_validation(const char* when) const {
  if (!log_ || log_->messages.empty()) return;
  std::string all = "--validate: " + std::to_string(log_->messages.size()) +
                    " validation message(s) " + when + ":";
  for (const auto& m : log_->messages) all += "\n  " + m;
  log_->messages.clear();
  throw VulkanError(all);
}

PhysicalDeviceChoice select_physical_device(VkInstance instance, VkSurfaceKHR surface) {
  uint32_t n = 0;
  PRT_VK(vkEnumeratePhysicalDevices(instance, &n, nullptr));
  std::vector<VkPhysicalDevice> devices(n);
  PRT_VK(vkEnumeratePhysicalDevices(instance, &n, devices.data()));
  const char* wanted = std::getenv("PRTLAB_VK_DEVICE");
  std::string seen;
  std::vector<PhysicalDeviceChoice> usable;
  for (VkPhysicalDevice d : devices) {
    PhysicalDeviceChoice c;
    c.device = d;
    vkGetPhysicalDeviceProperties(d, &c.properties);
    vkGetPhysicalDeviceMemoryProperties(d, &c.memory);
    seen += std::string(seen.empty() ? "" : ", ") + c.properties.deviceName;
    if (wanted && *wanted &&
        lower(c.properties.deviceName).find(lower(wanted)) == std::string::npos)
      continue;
    uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(d, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> q(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(d, &nq, q.data());
    for (uint32_t i = 0; i < nq; ++i) {
      if (!(q[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
      if (surface) {
        VkBool32 present = VK_FALSE;
        vkGetPhysicalDeviceSurfaceSupportKHR(d, i, surface, &present);
        if (!present) continue;
      }
      c.queue_family = i;
      usable.push_back(c);
      break;
    }
  }
  if (usable.empty()) {
    if (wanted && *wanted)
      throw VulkanError(std::string("PRTLAB_VK_DEVICE=") + wanted +
                        " matches no usable Vulkan device (devices: " + seen + ")");
    throw VulkanError(
        "no Vulkan device with a graphics queue" + std::string(surface ? " that can present" : "") +
        " (devices: " + (seen.empty() ? "none; install mesa-vulkan-drivers for lavapipe" : seen) +
        ")");
  }
  std::stable_sort(usable.begin(), usable.end(), [](const auto& a, const auto& b) {
    return type_rank(a.properties.deviceType) < type_rank(b.properties.deviceType);
  });
  return usable.front();
}

Device::Device(const PhysicalDeviceChoice& choice, const std::vector<const char*>& extensions)
    : choice_(choice) {
  float priority = 1.0f;
  VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qi.queueFamilyIndex = choice.queue_family;
  qi.queueCount = 1;
  qi.pQueuePriorities = &priority;
  VkDeviceCreateInfo ci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  ci.queueCreateInfoCount = 1;
  ci.pQueueCreateInfos = &qi;
  ci.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  ci.ppEnabledExtensionNames = extensions.data();
  PRT_VK(vkCreateDevice(choice.device, &ci, nullptr, &device_));
  vkGetDeviceQueue(device_, choice.queue_family, 0, &queue_);
}

Device::~Device() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    vkDestroyDevice(device_, nullptr);
  }
}

Device::Device(Device&& o) noexcept : choice_(o.choice_), device_(o.device_), queue_(o.queue_) {
  o.device_ = VK_NULL_HANDLE;
}

uint32_t Device::memory_type(uint32_t type_bits, VkMemoryPropertyFlags flags) const {
  for (uint32_t i = 0; i < choice_.memory.memoryTypeCount; ++i)
    if ((type_bits & (1u << i)) && (choice_.memory.memoryTypes[i].propertyFlags & flags) == flags)
      return i;
  throw VulkanError("no Vulkan memory type with flags " + std::to_string(flags) + " on " +
                    choice_.properties.deviceName);
}

namespace {
bool env_validate() {
  const char* v = std::getenv("PRTLAB_VK_VALIDATE");
  return v && std::strcmp(v, "1") == 0;
}
}  // namespace

HeadlessContext::HeadlessContext(bool validate)
    : instance(InstanceOptions{validate || env_validate(), {}}),
      device(select_physical_device(instance.handle()), {}) {}

}  // namespace prt::vk
