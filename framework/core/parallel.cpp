#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace prt {

int num_threads() {
  if (const char* env = std::getenv("PRTLAB_THREADS")) {
    int n = std::atoi(env);
    if (n > 0) return n;
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void parallel_for(size_t n, size_t chunk, const std::function<void(size_t, size_t, int)>& body) {
  if (n == 0) return;
  chunk = std::max<size_t>(1, chunk);
  int threads = static_cast<int>(std::min<size_t>(num_threads(), (n + chunk - 1) / chunk));
  if (threads <= 1) {
    for (size_t b = 0; b < n; b += chunk) body(b, std::min(n, b + chunk), 0);
    return;
  }
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int t) {
    for (;;) {
      size_t b = next.fetch_add(chunk);
      if (b >= n) return;
      try {
        body(b, std::min(n, b + chunk), t);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;  // stop handing out work
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace prt
