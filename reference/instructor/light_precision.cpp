// light_precision.cpp — instructor-only variants of Part 1 for the report's accumulation study
// (docs/report.md, section "light"). Not a student file: reference/ is absent from a student
// release, and the generated student lesson has no such variants (transfer/lesson_table.h).
//
// Both compute the same texel sum as Part 1, L_{k,c} = Σ_t L_c(ω_t) Y_k(ω_t) ΔΩ_t:
//   project_light_float32  each term formed in double, rounded to float and added to a float
//                          accumulator — what a float-only implementation does. Blocks of 4096
//                          texels in parallel, the blocks combined in float in block order
//                          (deterministic). With 1e5–1e6 dynamic range each addition loses the
//                          small terms against the running sum (drift ≈ 5e-3 relative).
//   project_light_exact    the terms summed in long double with Kahan compensation, one thread:
//                          the reference the float/double comparison is measured against.
#include <algorithm>
#include <vector>

#include "core/parallel.h"
#include "sh/sh.h"
#include "transfer/lesson_table.h"

namespace prt::instructor {

void project_light_float32(const EnvMap& env, int order, double* out) {
  const size_t nc = static_cast<size_t>(sh_count(order)), n = env.texel_count();
  constexpr size_t kBlock = 4096;
  const size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<float> partial(blocks * nc * 3, 0.0f);
  parallel_for(blocks, 1, [&](size_t b0, size_t b1, int) {
    std::vector<double> y(nc);
    for (size_t b = b0; b < b1; ++b) {
      float* acc = &partial[b * nc * 3];
      for (size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
        const EnvTexel t = env.texel(i);
        eval_sh(order, t.dir, y.data());
        for (size_t k = 0; k < nc; ++k)
          for (size_t c = 0; c < 3; ++c)
            acc[k * 3 + c] +=
                static_cast<float>(t.radiance[static_cast<int>(c)] * y[k] * t.solid_angle);
      }
    }
  });
  std::vector<float> total(nc * 3, 0.0f);
  for (size_t b = 0; b < blocks; ++b)
    for (size_t j = 0; j < nc * 3; ++j) total[j] += partial[b * nc * 3 + j];
  std::copy(total.begin(), total.end(), out);
}

void project_light_exact(const EnvMap& env, int order, double* out) {
  const size_t nc = static_cast<size_t>(sh_count(order));
  std::vector<long double> sum(nc * 3, 0.0L), comp(nc * 3, 0.0L);
  std::vector<double> y(nc);
  for (size_t i = 0; i < env.texel_count(); ++i) {
    const EnvTexel t = env.texel(i);
    eval_sh(order, t.dir, y.data());
    for (size_t k = 0; k < nc; ++k)
      for (size_t c = 0; c < 3; ++c) {
        // Kahan: comp carries the low-order bits lost by the previous addition.
        const size_t j = k * 3 + c;
        const long double term =
            static_cast<long double>(t.radiance[static_cast<int>(c)]) * y[k] * t.solid_angle -
            comp[j];
        const long double s = sum[j] + term;
        comp[j] = (s - sum[j]) - term;
        sum[j] = s;
      }
  }
  std::copy(sum.begin(), sum.end(), out);
}

}  // namespace prt::instructor
