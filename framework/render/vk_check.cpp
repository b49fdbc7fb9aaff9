#include "render/vk_check.h"

#include <cstring>

namespace prt::vk {

std::string result_name(VkResult r) {
  switch (r) {
#define PRT_CASE(x) \
  case x:           \
    return #x;
    PRT_CASE(VK_SUCCESS)
    PRT_CASE(VK_NOT_READY)
    PRT_CASE(VK_TIMEOUT)
    PRT_CASE(VK_EVENT_SET)
    PRT_CASE(VK_EVENT_RESET)
    PRT_CASE(VK_INCOMPLETE)
    PRT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    PRT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    PRT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    PRT_CASE(VK_ERROR_DEVICE_LOST)
    PRT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    PRT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    PRT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    PRT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    PRT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    PRT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    PRT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    PRT_CASE(VK_ERROR_FRAGMENTED_POOL)
    PRT_CASE(VK_ERROR_UNKNOWN)
    PRT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    PRT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    PRT_CASE(VK_ERROR_FRAGMENTATION)
    PRT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    PRT_CASE(VK_ERROR_SURFACE_LOST_KHR)
    PRT_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    PRT_CASE(VK_SUBOPTIMAL_KHR)
    PRT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    PRT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef PRT_CASE
    default:
      return "VkResult(" + std::to_string(static_cast<int>(r)) + ")";
  }
}

void throw_vk_error(VkResult r, const char* call, const char* file, int line) {
  // Print the path from framework/ on, as the TODO warnings do.
  const char* shown = std::strstr(file, "framework/");
  throw VulkanError(std::string(call) + " failed: " + result_name(r) + " at " +
                    (shown ? shown : file) + ":" + std::to_string(line));
}

}  // namespace prt::vk
