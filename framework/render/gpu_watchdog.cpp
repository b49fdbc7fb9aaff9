// The watchdog thread of render/gpu_watchdog.h.
#include "render/gpu_watchdog.h"

#include <utility>

#include "render/gpu_wait.h"

namespace prt::vk {

GpuWatchdog::GpuWatchdog() : seconds_(gpu_timeout_seconds()), thread_([this] { watch(); }) {}

GpuWatchdog::~GpuWatchdog() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void GpuWatchdog::arm(std::string note) {
  if (seconds_ == 0) return;
  {
    std::lock_guard<std::mutex> lock(m_);
    armed_ = true;
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(seconds_));
    note_ = std::move(note);
  }
  cv_.notify_all();
}

void GpuWatchdog::disarm() {
  std::lock_guard<std::mutex> lock(m_);
  armed_ = false;
}

void GpuWatchdog::watch() {
  std::unique_lock<std::mutex> lock(m_);
  while (!stop_) {
    if (!armed_) {
      cv_.wait(lock);
      continue;
    }
    const auto deadline = deadline_;
    cv_.wait_until(lock, deadline);
    // Still armed for the same call past its deadline: the call is stuck.
    if (!stop_ && armed_ && deadline_ == deadline && std::chrono::steady_clock::now() >= deadline)
      exit_gpu_hang(false, seconds_, note_);
  }
}

}  // namespace prt::vk
