// prtlab/analysis/sh_projection.cpp — texel quadrature (float / double / reference) and MC.
#include "analysis/sh_projection.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/parallel.h"
#include "sampling/pcg32.h"
#include "sampling/sphere_sampling.h"
#include "sh/sh.h"

namespace prt {
namespace {

template <typename Acc>
std::vector<double> project_blocks(const EnvMap& env, int order) {
  const size_t nc = static_cast<size_t>(sh_count(order)), n = env.texel_count();
  constexpr size_t kBlock = 4096;
  const size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(blocks * nc * 3, 0.0);
  parallel_for(blocks, 1, [&](size_t b0, size_t b1, int) {
    std::vector<double> y(nc);
    std::vector<Acc> acc(nc * 3);
    for (size_t b = b0; b < b1; ++b) {
      std::fill(acc.begin(), acc.end(), Acc(0));
      for (size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
        const EnvTexel t = env.texel(i);
        eval_sh(order, t.dir, y.data());
        for (size_t k = 0; k < nc; ++k)
          for (int c = 0; c < 3; ++c)
            acc[k * 3 + c] += static_cast<Acc>(t.radiance[c] * y[k] * t.solid_angle);
      }
      for (size_t j = 0; j < nc * 3; ++j) partial[b * nc * 3 + j] = static_cast<double>(acc[j]);
    }
  });
  // Combine the blocks in the same precision, in block order.
  std::vector<Acc> total(nc * 3, Acc(0));
  for (size_t b = 0; b < blocks; ++b)
    for (size_t j = 0; j < nc * 3; ++j) total[j] += static_cast<Acc>(partial[b * nc * 3 + j]);
  return {total.begin(), total.end()};
}

}  // namespace

std::vector<double> project_envmap(const EnvMap& env, int order, Accumulation acc) {
  if (order < 0) throw InputError("", "order", "must be >= 0, got " + std::to_string(order));
  return acc == Accumulation::Float ? project_blocks<float>(env, order) : project_blocks<double>(env, order);
}

std::vector<double> project_envmap_reference(const EnvMap& env, int order) {
  if (order < 0) throw InputError("", "order", "must be >= 0, got " + std::to_string(order));
  const size_t nc = static_cast<size_t>(sh_count(order));
  std::vector<long double> sum(nc * 3, 0.0L), comp(nc * 3, 0.0L);
  std::vector<double> y(nc);
  for (size_t i = 0; i < env.texel_count(); ++i) {
    const EnvTexel t = env.texel(i);
    eval_sh(order, t.dir, y.data());
    for (size_t k = 0; k < nc; ++k)
      for (int c = 0; c < 3; ++c) {
        // Kahan: comp carries the low-order bits lost by the previous addition.
        const size_t j = k * 3 + static_cast<size_t>(c);
        const long double term = static_cast<long double>(t.radiance[c]) * y[k] * t.solid_angle - comp[j];
        const long double s = sum[j] + term;
        comp[j] = (s - sum[j]) - term;
        sum[j] = s;
      }
  }
  return {sum.begin(), sum.end()};
}

std::vector<double> project_function_mc(const RadianceFn& fn, int order, size_t n, uint64_t seed,
                                        MonteCarloKind kind) {
  if (n < 1) throw InputError("", "samples", "must be >= 1");
  const size_t nc = static_cast<size_t>(sh_count(order));
  std::vector<glm::dvec3> dirs;
  if (kind == MonteCarloKind::Stratified) {
    dirs = sample_sphere_stratified(n, seed);
  } else {
    Pcg32 rng(seed, 7);  // stream 7: unrelated to the sampling module's streams 1 and 2
    dirs.resize(n);
    for (auto& d : dirs) {
      const double u1 = rng.next_double(), u2 = rng.next_double();
      d = square_to_uniform_sphere({u1, u2});
    }
  }
  std::vector<double> out(nc * 3, 0.0), y(nc);
  for (const auto& d : dirs) {
    const glm::dvec3 L = fn(d);
    eval_sh(order, d, y.data());
    for (size_t k = 0; k < nc; ++k)
      for (int c = 0; c < 3; ++c) out[k * 3 + c] += L[c] * y[k];
  }
  const double w = 4.0 * M_PI / static_cast<double>(n);
  for (double& v : out) v *= w;
  return out;
}

EnvMap sample_envmap_at_centres(const RadianceFn& fn, EnvLayout layout, int res, const char* name) {
  return bake_envmap(fn, layout, res, 1, std::string("analytic:") + name);
}

}  // namespace prt
