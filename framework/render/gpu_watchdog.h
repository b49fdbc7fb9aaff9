// prtlab/render/gpu_watchdog.h — a bound on the GPU calls that take no timeout.
//
// wait_fence_or_exit (render/gpu_wait.h) bounds the waits that take one. Some calls block on the
// GPU without: lavapipe's vkQueuePresentKHR waits until the frame it presents is rendered (seen
// in the viewer: a frame of hours blocked there, not in the fence wait after it), and
// vkAcquireNextImageKHR may wait for an image the stuck frame holds. A GpuWatchdog is a thread
// that sleeps until armed; armed for a call and not disarmed within gpu_timeout_seconds(), it
// ends the process as wait_fence_or_exit does (exit_gpu_hang: the message names the shaders,
// exit status 3), from its own thread, since the blocked one never returns.
//   vk::GpuWatchdog dog;           // one per window; 0 s (PRTLAB_GPU_TIMEOUT_S=0): never fires
//   dog.arm(note); present(); dog.disarm();
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace prt::vk {

class GpuWatchdog {
 public:
  GpuWatchdog();
  ~GpuWatchdog();
  GpuWatchdog(const GpuWatchdog&) = delete;
  GpuWatchdog& operator=(const GpuWatchdog&) = delete;

  /// From now, gpu_timeout_seconds() until disarm(); `note` as wait_fence_or_exit's.
  void arm(std::string note);
  void disarm();

 private:
  void watch();

  double seconds_;
  std::mutex m_;
  std::condition_variable cv_;
  bool armed_ = false;
  bool stop_ = false;
  std::chrono::steady_clock::time_point deadline_;
  std::string note_;
  std::thread thread_;  // last: started once the rest is initialised
};

}  // namespace prt::vk
