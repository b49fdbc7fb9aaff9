// Bounded fence waits (render/gpu_wait.h).
#include "render/gpu_wait.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "render/vk_check.h"

namespace prt::vk {

double gpu_timeout_seconds() {
  const char* v = std::getenv("PRTLAB_GPU_TIMEOUT_S");
  if (!v || !*v) return kDefaultGpuTimeoutS;
  char* end = nullptr;
  const double s = std::strtod(v, &end);
  // Up to a year: beyond it the nanoseconds below would leave uint64_t.
  if (end == v || *end != '\0' || !std::isfinite(s) || s < 0 || s > 3.2e7)
    throw InputError(
        "PRTLAB_GPU_TIMEOUT_S", "",
        std::string("expected seconds in [0, 3.2e7] (0: wait forever), got \"") + v + "\"");
  return s;
}

void wait_fence_or_exit(VkDevice device, VkFence fence, const std::string& note) {
  const double s = gpu_timeout_seconds();
  const uint64_t ns = s == 0 ? UINT64_MAX : static_cast<uint64_t>(s * 1e9);
  const VkResult r = vkWaitForFences(device, 1, &fence, VK_TRUE, ns);
  if (r == VK_SUCCESS) return;
  if (r != VK_TIMEOUT && r != VK_ERROR_DEVICE_LOST)
    throw_vk_error(r, "vkWaitForFences", __FILE__, __LINE__);
  exit_gpu_hang(r == VK_ERROR_DEVICE_LOST, s, note);
}

void exit_gpu_hang(bool device_lost, double seconds, const std::string& note) {
  char limit[64];
  std::snprintf(limit, sizeof limit, "%g s", seconds);
  const std::string what =
      !device_lost ? std::string("the GPU did not finish a frame within ") + limit +
                         " (PRTLAB_GPU_TIMEOUT_S)"
                   : "the GPU device was lost (VK_ERROR_DEVICE_LOST: the driver reset it, "
                     "usually after a shader ran too long)";
  std::fprintf(stderr, "prtlab: error: %s: %s\n", what.c_str(),
               note.empty() ? "a shader of the frame never ends?" : note.c_str());
  std::fflush(stderr);
  std::fflush(stdout);
  std::_Exit(exit_status::kInternal);
}

std::string lesson_shader_hang_note(const std::vector<std::string>& files) {
  std::string list;
  for (size_t i = 0; i < files.size(); ++i)
    if (std::find(files.begin(), files.begin() + i, files[i]) == files.begin() + i)
      list += (list.empty() ? "" : ", ") + files[i];
  return "the frame ran the lesson's shader " +
         (list.empty() ? std::string("(built into the binary)") : list) +
         " — most likely a loop in it never ends: a counter that is never incremented "
         "(for (uint k = 0u; k < coeffs; ++k)) or a condition that stays true";
}

}  // namespace prt::vk
