// prtlab/render/vk_check.h — turning VkResult codes into exceptions with a place.
//
// PRT_VK(vkCreateBuffer(...)) throws VulkanError("vkCreateBuffer(...) failed:
// VK_ERROR_OUT_OF_DEVICE_MEMORY at framework/render/vk_resources.cpp:42") for any result other
// than VK_SUCCESS. The CLI maps VulkanError (a std::runtime_error) to exit status 3.
// Internal to framework/render and framework/apps/viewer: no other module sees Vulkan types.
#pragma once

#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace prt::vk {

/// A Vulkan call failed, or (under --validate) the validation layer reported a message.
class VulkanError : public std::runtime_error {
 public:
  explicit VulkanError(const std::string& what) : std::runtime_error(what) {}
};

/// "VK_ERROR_DEVICE_LOST" etc.; "VkResult(<n>)" for codes this table does not know.
std::string result_name(VkResult r);

[[noreturn]] void throw_vk_error(VkResult r, const char* call, const char* file, int line);

}  // namespace prt::vk

#define PRT_VK(call)                                                        \
  do {                                                                      \
    VkResult prt_vk_result_ = (call);                                       \
    if (prt_vk_result_ != VK_SUCCESS)                                       \
      ::prt::vk::throw_vk_error(prt_vk_result_, #call, __FILE__, __LINE__); \
  } while (0)
