// prtlab/render/gpu_wait.h — waiting for the GPU, with a bound.
//
// A shader that never ends (a loop whose counter never advances: `for (uint k = 0u; k < coeffs;)`)
// keeps a GPU's queue busy forever: vkWaitForFences(UINT64_MAX) never returns, and neither would
// the vkDeviceWaitIdle / vkDestroyDevice of any destructor after it. A driver may reset the
// device after some seconds and report VK_ERROR_DEVICE_LOST instead. lavapipe's compiler ends
// each loop after 65 535 iterations (measured: the ++k forgotten renders 65 535 × T_0·L_0 in
// 2 s), but it has no watchdog: a shader of 60 000 × 400 sin per vertex ran past 15 s (killed
// there) with the old unbounded wait.
// wait_fence_or_exit waits at most gpu_timeout_seconds(); on a timeout or a lost device it prints
//   prtlab: error: the GPU did not finish a frame within 120 s (PRTLAB_GPU_TIMEOUT_S): <note>
// where the note names the lesson's shader files the frame ran, and ends the process
// at once with exit status 3 (std::_Exit: nothing is unwound, since every destructor would wait
// for the device again) — as a failed PRT_ASSERT does (core/error.h).
#pragma once

#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace prt::vk {

/// PRTLAB_GPU_TIMEOUT_S (seconds, > 0; "0" waits forever), else kDefaultGpuTimeoutS. A malformed
/// value is an InputError naming the variable.
double gpu_timeout_seconds();

/// The default bound: the largest shipped scene renders in seconds on lavapipe, so two minutes
/// is a hang, not a slow frame (8192² and 1M vertices: set PRTLAB_GPU_TIMEOUT_S).
constexpr double kDefaultGpuTimeoutS = 120;

/// Wait for `fence`; on VK_TIMEOUT or VK_ERROR_DEVICE_LOST print the message above with `note`
/// and _Exit(3). Any other failure throws VulkanError (vk_check.h).
void wait_fence_or_exit(VkDevice device, VkFence fence, const std::string& note);

/// Print the message above (device_lost: the VK_ERROR_DEVICE_LOST wording) and _Exit(3).
[[noreturn]] void exit_gpu_hang(bool device_lost, double seconds, const std::string& note);

/// The note of a frame that ran the lesson's shader `files` (duplicates listed once; none: the
/// copy built into the binary) and what most likely never ends in it.
std::string lesson_shader_hang_note(const std::vector<std::string>& files);

}  // namespace prt::vk
