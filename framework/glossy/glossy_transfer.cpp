// prtlab/glossy/glossy_transfer.cpp — transfer matrices, the zonal convolution at R, and the
// brute-force texel integral.
#include "glossy/glossy_transfer.h"

#include <algorithm>
#include <vector>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "sh/sh.h"

namespace prt {
namespace {

/// The shared loop of both modes: M_jk = w Σ_i [visible_i] max(0, n·ω_i) Y_j Y_k. Each sample's
/// weight first (0 below the horizon or where blocked), then its outer product Y Yᵀ on the upper
/// triangle (K(K+1)/2 products per sample instead of K²), mirrored at the end.
void accumulate_matrix(const TransferVertex& v, const SampleSet& samples, const uint8_t* occluded,
                       double* M) {
  const int K = samples.coeffs;
  const size_t KK = static_cast<size_t>(K) * static_cast<size_t>(K);
  std::fill(M, M + KK, 0.0);
  const glm::dvec3 n = v.normal;
  for (size_t s = 0; s < samples.count(); ++s) {
    const double cosine = glm::dot(n, samples.dirs[s]);
    const bool visible = cosine > 0.0 && !(occluded && occluded[s]);
    if (!visible) continue;
    const double* basis = samples.sh_of(s);
    for (int j = 0; j < K; ++j) {
      const double wy = cosine * basis[j];
      double* row = M + static_cast<size_t>(j) * K;
      for (int k = j; k < K; ++k) row[k] += wy * basis[k];
    }
  }
  for (int j = 0; j < K; ++j) {
    for (int k = j; k < K; ++k) {
      const double m = samples.weight * M[static_cast<size_t>(j) * K + k];
      M[static_cast<size_t>(j) * K + k] = m;
      M[static_cast<size_t>(k) * K + j] = m;
    }
  }
}

}  // namespace

void glossy_matrix_unshadowed(const TransferVertex& v, const SampleSet& samples, double* M) {
  accumulate_matrix(v, samples, nullptr, M);
}

void glossy_matrix_shadowed(const TransferVertex& v, const SampleSet& samples,
                            const VertexVisibility& vis, double* M) {
  PRT_ASSERT(vis.occluded != nullptr, "glossy_matrix_shadowed: visibility flags");
  accumulate_matrix(v, samples, vis.occluded, M);
}

std::vector<float> leading_block(const float* M, int stride, int coeffs) {
  PRT_ASSERT(coeffs >= 1 && coeffs <= stride, "leading_block: 1 <= coeffs <= stride");
  std::vector<float> block(static_cast<size_t>(coeffs) * static_cast<size_t>(coeffs));
  for (int j = 0; j < coeffs; ++j)
    std::copy_n(M + static_cast<size_t>(j) * static_cast<size_t>(stride), coeffs,
                block.begin() + static_cast<std::ptrdiff_t>(j) * coeffs);
  return block;
}

glm::dvec3 reflect_view(const glm::dvec3& n, const glm::dvec3& view) {
  return 2.0 * glm::dot(n, view) * n - view;
}

glm::dvec3 glossy_shade(const GlossyLobe& lobe, int order, const double* transferred,
                        const glm::dvec3& R) {
  PRT_ASSERT(order >= 0 && order <= lobe.order(), "glossy_shade: order <= lobe.order()");
  std::vector<double> y(static_cast<size_t>(sh_count(order)));
  eval_sh(order, glm::normalize(R), y.data());
  glm::dvec3 b(0.0);
  for (int l = 0; l <= order; ++l) {
    glm::dvec3 band(0.0);
    for (int k = sh_index(l, -l); k <= sh_index(l, l); ++k)
      band += y[static_cast<size_t>(k)] * glm::dvec3(transferred[3 * size_t(k)],
                                                     transferred[3 * size_t(k) + 1],
                                                     transferred[3 * size_t(k) + 2]);
    b += lobe.factors[static_cast<size_t>(l)] * band;  // Funk–Hecke: (G ∗ L')_lm = Ĝ_l L'_lm
  }
  return b;
}

glm::dvec3 glossy_radiance(const GlossyLobe& lobe, const GlossyApplyFn& apply, const float* M,
                           int stride, int order, const double* light, const glm::dvec3& n,
                           const glm::dvec3& view) {
  PRT_ASSERT(static_cast<bool>(apply), "glossy_radiance: a glossy_apply");
  const int coeffs = sh_count(order);
  std::vector<double> transferred(static_cast<size_t>(coeffs) * 3, 0.0);
  if (coeffs == stride)
    apply(M, coeffs, light, transferred.data());
  else
    apply(leading_block(M, stride, coeffs).data(), coeffs, light, transferred.data());
  return glossy_shade(lobe, order, transferred.data(), reflect_view(n, view));
}

glm::dvec3 brute_force_glossy(const EnvMap& env, const std::function<double(double)>& lobe,
                              const glm::dvec3& n, const glm::dvec3& R, const Visibility* vis,
                              const glm::dvec3& origin) {
  std::vector<VisRay> rays;
  std::vector<EnvTexel> texels;
  for (size_t t = 0; t < env.texel_count(); ++t) {
    EnvTexel tx = env.texel(t);
    if (glm::dot(n, tx.dir) <= 0.0) continue;
    texels.push_back(tx);
    if (vis) rays.push_back({origin, tx.dir, 1e30});
  }
  std::vector<uint8_t> occluded(texels.size(), 0);
  if (vis && !rays.empty()) vis->occluded_stream(rays.data(), rays.size(), occluded.data());
  glm::dvec3 sum(0.0);
  for (size_t t = 0; t < texels.size(); ++t) {
    if (occluded[t]) continue;
    const EnvTexel& tx = texels[t];
    sum += lobe(glm::dot(R, tx.dir)) * glm::dot(n, tx.dir) * tx.solid_angle * tx.radiance;
  }
  return sum;
}

}  // namespace prt
