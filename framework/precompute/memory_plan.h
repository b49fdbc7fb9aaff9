// prtlab/precompute/memory_plan.h — what `prtlab precompute` will hold in memory, and the chunks
// that keep the interreflection hit records within a budget; planned and printed before any
// work, like the glossy check (glossy/glossy_memory.h).
//
// Two parts (figures per vertex, V vertices, T ≈ 2V triangles, K coefficients):
//   fixed    held whatever the chunking: the mesh (24 B a vertex + 12 B a triangle), the ray
//            origins (24 B), the albedo (2 × 8 B), Embree's BVH (kBvhBytesPerTriangle, measured),
//            the transfer arrays (8·K B a double array: 1 for shadowed, 3 while the bounces run —
//            the sum, the previous bounce, the new one — and 4·K B per float32 result),
//            the glossy matrices, and the per-thread ray buffers (16 vertices × samples ×
//            80 B of RTCRayHit);
//   records  the hit records of one chunk, bounded as if every ray were blocked
//            (hit_store.h: hit_bytes_bound_per_vertex, 14 B a ray + 4 B a vertex: ≈ 14 KiB a
//            vertex at 1024 samples; in practice half the rays are below the horizon and a
//            third of the rest blocked, so a chunk holds ≈ 1/6 of its bound).
// chunk_vertices = (budget − fixed) / bound per vertex, a multiple of 16. One chunk: the records
// stay in memory; several: each is spilled to an anonymous scratch file (hit_store.h).
//
// The budget: --memory-budget, else half the memory available to this process (the smaller of
// /proc/meminfo's MemAvailable and the cgroup's memory.max − memory.current): half, because a
// grading machine runs several precomputes at once (prtgrade grade --parallel) and each sees the
// same free memory. A budget below fixed + one 16-vertex chunk is an InputError naming the
// option and the least budget that works.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace prt {

/// Embree 3.13 BVH (RTC_BUILD_QUALITY_HIGH, one triangle geometry) per triangle, measured as the
/// growth of peak RSS while Visibility builds a 2M-triangle mesh (`prtlab bench scale` reports
/// bvh_rss_bytes, so the figure can be checked), rounded up.
constexpr uint64_t kBvhBytesPerTriangle = 160;

/// What the planner needs to know about the run.
struct MemoryInputs {
  size_t vertices = 0, triangles = 0;
  int coeffs = 1;
  size_t samples = 0;  ///< directions of the sample set (0: no transfer computed)
  int threads = 1;
  bool trace = false;         ///< rays are traced (a BVH is built)
  bool hits = false;          ///< interreflection: hit records are kept
  int double_arrays = 0;      ///< V × K double arrays alive at the peak
  int float_arrays = 0;       ///< V × K float32 results
  uint64_t glossy_bytes = 0;  ///< glossy matrices (glossy_memory.h), all modes
};

struct MemoryPlan {
  uint64_t budget = 0;                   ///< bytes the run may use
  std::string budget_source;             ///< "--memory-budget", or what the default was taken from
  uint64_t fixed_bytes = 0;              ///< see the file comment
  uint64_t record_bytes_per_vertex = 0;  ///< bound, 0 without hit records
  size_t chunk_vertices = 0;             ///< 0: no hit records; else a multiple of 16 (≥ 16)
  size_t chunks = 0;                     ///< 1: records in memory; > 1: spilled
  uint64_t peak_bytes = 0;               ///< fixed + one chunk's bound
  std::string line;                      ///< one line for the log (format_memory_plan)
};

/// The plan for `in` under `budget` (nullopt: the default above). scratch_dir is only named in
/// the line. Throws InputError(scene, "--memory-budget", …) when the budget cannot hold it.
MemoryPlan plan_memory(const MemoryInputs& in, std::optional<uint64_t> budget,
                       const std::string& scratch_dir, const std::string& scene);

/// Bytes this process may still allocate (see above); 0 if neither source can be read.
uint64_t available_memory_bytes();

/// "4G", "512M", "1.5GiB", "300MB", "123456" (bytes; K/M/G/T and their -iB/-B forms are powers of
/// 1024). Returns false for anything else (a negative, empty or unknown unit).
bool parse_memory_size(const std::string& text, uint64_t* bytes);

/// 1536 → "1.5 KiB", 3 << 30 → "3.0 GiB".
std::string format_bytes(uint64_t bytes);

}  // namespace prt
