#include "transfer/vertex_order.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace prt {
namespace {

/// The low 21 bits of v spread to every third bit (bit i → bit 3i).
uint64_t spread3(uint32_t v) {
  uint64_t x = v & 0x1FFFFFu;
  x = (x | x << 32) & 0x001F00000000FFFFull;
  x = (x | x << 16) & 0x001F0000FF0000FFull;
  x = (x | x << 8) & 0x100F00F00F00F00Full;
  x = (x | x << 4) & 0x10C30C30C30C30C3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

}  // namespace

uint64_t morton_code(uint32_t x, uint32_t y, uint32_t z) {
  return spread3(x) | spread3(y) << 1 | spread3(z) << 2;
}

std::vector<uint32_t> morton_order(const std::vector<glm::vec3>& points) {
  const size_t n = points.size();
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const glm::vec3& p : points)
    for (int a = 0; a < 3; ++a)
      if (std::isfinite(p[a]))
        lo[a] = std::min(lo[a], double(p[a])), hi[a] = std::max(hi[a], double(p[a]));
  double extent = 0;
  for (int a = 0; a < 3; ++a)
    if (hi[a] >= lo[a]) extent = std::max(extent, hi[a] - lo[a]);
  const double cells = double((1u << kMortonBits) - 1);
  const double scale = extent > 0 ? cells / extent : 0;
  std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
  for (size_t i = 0; i < n; ++i) {
    uint32_t q[3];
    for (int a = 0; a < 3; ++a) {
      const double t = (double(points[i][a]) - lo[a]) * scale;  // in [0, cells]
      q[a] = std::isfinite(t) ? uint32_t(std::clamp(t, 0.0, cells)) : 0u;
    }
    keyed[i] = {morton_code(q[0], q[1], q[2]), static_cast<uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<uint32_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = keyed[i].second;
  return order;
}

}  // namespace prt
