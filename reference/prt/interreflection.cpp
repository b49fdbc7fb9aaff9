// interreflection.cpp — Part 4 (bonus): one bounce of diffuse interreflection, in SH.
//
// What it is for: light blocked at a vertex lit the surface its ray hit, which reflects part
// of it back. The framework calls this once per bounce b = 1 … bounces with T^{b−1} (T⁰ = the
// shadowed transfer) and sums: interreflected = shadowed + T¹ + … + T^bounces. The rays were
// traced once, before bounce 1; their hits are reused for every bounce.
// What you may change: the body of transfer_bounce (keep the signature: transfer/lesson.h
// declares it); you may add helpers in this file.
// Handout: docs/handout.md#part-4
#include <cstddef>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "transfer/lesson.h"

namespace prt::parts {

constexpr double kPi = std::numbers::pi;  // the lesson's formulas spell π kPi

// One bounce [Sloan02, §5]:
//   T^b_k(x) = (ρ/π) ∫ (1 − V(x, ω)) max(0, n·ω) T^{b−1}_k(hit(x, ω)) dω
//            ≈ (ρ/π) · w · Σ_{i: occluded} max(0, n·ω_i) · T^{b−1}_k(hit_i)
//   hit_i = vis.hits[i] (triangle + barycentrics of the first surface the ray met);
//   prev.interpolate(hit_i, t) writes T^{b−1}_k at that point into t[0 … prev.coeffs()).
//   T^{b−1} already holds the hit surface's own ρ/π: multiply by this vertex's ρ/π only.
//   Output one bounce: no sum over bounces, no T^{b−1}(x) added, no recursion.
void transfer_bounce(const TransferVertex& v, const SampleSet& samples, const VertexVisibility& vis,
                     const TransferField& prev, double* out) {
  std::vector<double> t(static_cast<size_t>(prev.coeffs()));
  // BEGIN SOLUTION
  // HINT: like Part 3, but only over the occluded samples, and with T^{b−1}(hit) in place of
  // HINT: Y_k(ω_i). The weight is still samples.weight = 4π/N.
  const double scale = v.albedo / kPi * samples.weight;
  for (size_t i = 0; i < samples.count(); ++i) {
    const double cos_theta = glm::dot(v.normal, samples.dirs[i]);
    if (cos_theta <= 0.0 || !vis.occluded[i]) continue;
    prev.interpolate(vis.hits[i], t.data());
    for (int k = 0; k < prev.coeffs(); ++k) out[k] += scale * cos_theta * t[k];
  }
  // END SOLUTION
}

}  // namespace prt::parts
