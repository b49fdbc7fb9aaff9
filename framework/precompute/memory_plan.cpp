#include "precompute/memory_plan.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "transfer/hit_store.h"

namespace prt {
namespace {

std::string grouped(uint64_t n) {  // 73728 → "73,728"
  std::string s = std::to_string(n), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

/// A number from a file such as /sys/fs/cgroup/memory.max ("max" or unreadable: 0).
uint64_t read_number(const std::string& path) {
  std::ifstream f(path);
  std::string s;
  if (!(f >> s) || s.empty() || !std::isdigit(static_cast<unsigned char>(s[0]))) return 0;
  return std::stoull(s);
}

}  // namespace

std::string format_bytes(uint64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double x = static_cast<double>(bytes);
  int u = 0;
  while (x >= 1024.0 && u < 4) x /= 1024.0, ++u;
  char buf[32];
  if (u == 0)
    std::snprintf(buf, sizeof buf, "%llu B", static_cast<unsigned long long>(bytes));
  else
    std::snprintf(buf, sizeof buf, "%.1f %s", x, units[u]);
  return buf;
}

uint64_t available_memory_bytes() {
  uint64_t avail = 0;
  std::ifstream f("/proc/meminfo");
  std::string key;
  uint64_t kib = 0;
  std::string unit;
  while (f >> key >> kib >> unit)
    if (key == "MemAvailable:") {
      avail = kib * 1024;
      break;
    }
  const uint64_t max = read_number("/sys/fs/cgroup/memory.max");
  if (max > 0) {
    const uint64_t used = read_number("/sys/fs/cgroup/memory.current");
    const uint64_t left = max > used ? max - used : 0;
    avail = avail == 0 ? left : std::min(avail, left);
  }
  return avail;
}

bool parse_memory_size(const std::string& text, uint64_t* bytes) {
  size_t i = 0;
  while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.'))
    ++i;
  if (i == 0) return false;
  double value = 0;
  try {
    size_t used = 0;
    value = std::stod(text.substr(0, i), &used);
    if (used != i) return false;
  } catch (...) {
    return false;
  }
  std::string unit = text.substr(i);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (unit.size() > 1 && unit.back() == 'B') unit.pop_back();  // "MB", "MiB" → "M", "MI"
  if (unit.size() > 1 && unit.back() == 'I') unit.pop_back();
  double scale = 1;
  if (unit == "" || unit == "B")
    scale = 1;
  else if (unit == "K")
    scale = 1024.0;
  else if (unit == "M")
    scale = 1024.0 * 1024;
  else if (unit == "G")
    scale = 1024.0 * 1024 * 1024;
  else if (unit == "T")
    scale = 1024.0 * 1024 * 1024 * 1024;
  else
    return false;
  const double b = value * scale;
  if (!(b >= 1) || b > 1.8e19) return false;
  *bytes = static_cast<uint64_t>(b);
  return true;
}

MemoryPlan plan_memory(const MemoryInputs& in, std::optional<uint64_t> budget,
                       const std::string& scratch_dir, const std::string& scene) {
  MemoryPlan p;
  const uint64_t V = in.vertices, T = in.triangles, K = static_cast<uint64_t>(in.coeffs);
  p.fixed_bytes = V * 24 + T * 12 + V * 16;  // mesh, albedo (inputs + solver)
  if (in.trace) {
    p.fixed_bytes += V * 24 + T * kBvhBytesPerTriangle;  // ray origins, BVH
    p.fixed_bytes += static_cast<uint64_t>(in.threads) * HitStore::kBlockVertices * in.samples * 84;
  }
  p.fixed_bytes +=
      V * K *
      (8 * static_cast<uint64_t>(in.double_arrays) + 4 * static_cast<uint64_t>(in.float_arrays));
  p.fixed_bytes += in.glossy_bytes;
  if (budget) {
    p.budget = *budget;
    p.budget_source = "--memory-budget";
  } else {
    const uint64_t avail = available_memory_bytes();
    // Unknown (no /proc): assume the records fit, as before chunking existed.
    p.budget = avail > 0 ? avail / 2 : UINT64_MAX;
    p.budget_source =
        avail > 0 ? "half the available " + format_bytes(avail) : "available memory unknown";
  }
  const std::string head = grouped(V) + " vertices × " + std::to_string(K) +
                           " coefficients: " + "arrays, mesh and BVH ≈ " +
                           format_bytes(p.fixed_bytes);
  const std::string budget_text =
      "budget " + (p.budget == UINT64_MAX ? std::string("unlimited") : format_bytes(p.budget)) +
      " (" + p.budget_source + ")";
  if (!in.hits || V == 0) {
    p.peak_bytes = p.fixed_bytes;
    p.line = "memory: " + head + "; no hit records (no interreflection to compute); " + budget_text;
    return p;
  }
  p.record_bytes_per_vertex = hit_bytes_bound_per_vertex(in.samples);
  const uint64_t block = HitStore::kBlockVertices;
  const uint64_t least = p.fixed_bytes + block * p.record_bytes_per_vertex;
  if (p.budget < least)
    throw InputError(scene, budget ? "--memory-budget" : "available memory",
                     budget_text + " is less than the " + format_bytes(least) +
                         " this run needs at least (" + head +
                         ", plus the hit records of 16 vertices); give a larger --memory-budget, "
                         "fewer --samples, or a coarser mesh");
  const uint64_t fit = (p.budget - p.fixed_bytes) / p.record_bytes_per_vertex / block * block;
  p.chunk_vertices = static_cast<size_t>(std::min<uint64_t>(fit, (V + block - 1) / block * block));
  p.chunks = (V + p.chunk_vertices - 1) / p.chunk_vertices;
  p.peak_bytes = p.fixed_bytes + p.chunk_vertices * p.record_bytes_per_vertex;
  const std::string records = "hit records ≤ " + format_bytes(p.record_bytes_per_vertex) +
                              " a vertex (" + std::to_string(in.samples) + " rays × " +
                              std::to_string(hit_record_bytes(in.samples)) +
                              " B if all were blocked)";
  const std::string where =
      p.chunks == 1
          ? "1 chunk, records in memory"
          : grouped(p.chunks) + " chunks of " + grouped(p.chunk_vertices) +
                " vertices, records spilled to an unnamed scratch file in " +
                (scratch_dir.empty() ? std::string("the temporary directory") : scratch_dir);
  p.line = "memory: " + head + "; " + records + "; " + budget_text + ": " + where + "; peak ≤ " +
           format_bytes(p.peak_bytes);
  return p;
}

}  // namespace prt
