// prtlab/core/parallel.h — the framework's one parallel loop.
//
// parallel_for(n, body) calls body(begin, end, thread_index) over contiguous chunks of [0, n) on
// num_threads() threads (PRTLAB_THREADS, else std::thread::hardware_concurrency()).
// Determinism: each index is handled by exactly one call and every result is written to its
// own slot, so results do not depend on the thread count or on scheduling.
// An exception thrown in any body is rethrown (the first one) after all threads have joined.
#pragma once

#include <cstddef>
#include <functional>

namespace prt {
int num_threads();
void parallel_for(size_t n, size_t chunk,
                  const std::function<void(size_t begin, size_t end, int thread)>& body);
}  // namespace prt
