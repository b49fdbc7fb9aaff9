// prtlab/transfer/gather_prefetch.h — the prefetches of a bounce's gathers (the solver's own;
// not part of the lesson API).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "transfer/hit_store.h"

namespace prt {

/// Prefetches for the bounce gathers (TransferSolver::bounce). The lesson's
/// prev.interpolate(hit) loads the hit triangle's three vertex indices, then those vertices'
/// rows of T^{b−1}: two dependent loads, both at random places of arrays larger than the L2
/// cache (7 MB of rows at 100k vertices, order 2; 72 MB at 1M). Unprefetched, ~80% of a bounce
/// was interpolate(), most of it waiting on those two misses (perf annotate). The framework
/// knows every vertex's hit triangles before the lesson runs, so it asks for them ahead: the
/// triangles' indices two vertices ahead, then (those indices in cache by then) the rows one
/// vertex ahead. Prefetches change no value: the results are the same bits.
class GatherPrefetch {
 public:
  GatherPrefetch(const std::vector<uint32_t>& indices, const std::vector<double>& rows,
                 size_t coeffs)
      : indices_(indices.data()),
        rows_(reinterpret_cast<const char*>(rows.data())),
        row_bytes_(coeffs * sizeof(double)) {}

  /// The index triples of the hit triangles of block vertex i.
  void triangles(const HitBlockView& block, size_t i) const {
    for (uint32_t r = block.begin(i); r < block.end(i); ++r)
      __builtin_prefetch(indices_ + 3 * static_cast<size_t>(block.triangle(r)));
  }
  /// The rows of T^{b−1} of those triangles' vertices (every cache line a row touches).
  void rows(const HitBlockView& block, size_t i) const {
    for (uint32_t r = block.begin(i); r < block.end(i); ++r) {
      const uint32_t* t = indices_ + 3 * static_cast<size_t>(block.triangle(r));
      for (int k = 0; k < 3; ++k) {
        const char* row = rows_ + static_cast<size_t>(t[k]) * row_bytes_;
        for (size_t o = 0; o < row_bytes_; o += kLine) __builtin_prefetch(row + o);
        __builtin_prefetch(row + row_bytes_ - 1);
      }
    }
  }

 private:
  static constexpr size_t kLine = 64;
  const uint32_t* indices_;
  const char* rows_;
  size_t row_bytes_;
};

}  // namespace prt
