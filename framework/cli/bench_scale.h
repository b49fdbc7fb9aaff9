// prtlab/cli/bench_scale.h — `prtlab bench scale`: how the precompute's cost grows with the mesh.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "transfer/lesson_table.h"

namespace prt::cli {

struct ScaleOptions {
  std::vector<size_t> vertices = {10000, 100000, 1000000};  ///< target sizes (±2%)
  std::vector<int> orders = {2, 4};
  int samples = 1024;
  int bounces = 2;
  int rounds = 3;                       ///< raw/shadowed rounds below 500k vertices (1 above)
  uint64_t memory_budget = 4ull << 30;  ///< the hit-record chunks, as precompute plans them
  std::string scratch_dir;              ///< where spilled records go ("": the temporary directory)
};

/// CPU seconds of this process, all threads (user + system, getrusage): unlike wall time, not
/// inflated by waiting for a core on a loaded machine (other processes' memory traffic still is).
double cpu_seconds();
/// The 1, 5 and 15 minute load averages (/proc/loadavg), as a JSON array.
nlohmann::json load_average();

/// Per size and order, in one process: raw Embree and the shadowed pass on the same rays
/// (ratio), the shadowed pass with hit records, each bounce (relative to the shadowed pass),
/// the spill's write/read time, peak RSS (VmHWM, reset per size), and the load average.
/// Mesh: the `bench transfer` scene (open box + sphere) tessellated to each size.
nlohmann::json bench_scale(const Lesson& lesson, const ScaleOptions& options);

}  // namespace prt::cli
