#include "core/error.h"
#include "transfer/lesson.h"

namespace prt {

void TransferField::interpolate(const SampleHit& hit, double* out) const {
  PRT_ASSERT(hit.triangle != UINT32_MAX, "interpolate() needs a hit (triangle != UINT32_MAX)");
  const size_t t = 3 * static_cast<size_t>(hit.triangle);
  PRT_ASSERT(t + 2 < indices_.size(), "hit triangle out of range");
  const size_t n = static_cast<size_t>(coeffs_);
  const double* t0 = &transfer_[indices_[t] * n];
  const double* t1 = &transfer_[indices_[t + 1] * n];
  const double* t2 = &transfer_[indices_[t + 2] * n];
  // Embree's barycentrics: p = (1−u−v)·p0 + u·p1 + v·p2.
  const double u = hit.u, v = hit.v, w = 1.0 - u - v;
  for (size_t k = 0; k < n; ++k) out[k] = w * t0[k] + u * t1[k] + v * t2[k];
}

}  // namespace prt
