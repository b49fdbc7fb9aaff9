// Glossy bonus reference: glossy_apply against the definition on matrices whose product is
// known (identity, single entries, a non-symmetric matrix), and against the framework's path
// on a real transfer matrix under a single-coefficient light.
#include "glossy/glossy_transfer.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sampling/sample_set.h"
#include "sh/sh.h"
#include "transfer/lesson.h"

namespace prt {
namespace {

std::vector<double> ramp_light(int K) {  // distinct values in every slot: catches index mix-ups
  std::vector<double> L(size_t(K) * 3);
  for (int i = 0; i < 3 * K; ++i) L[i] = 0.5 + 0.25 * i - 0.01 * i * i;
  return L;
}

TEST(GlossyApply, IdentityReturnsTheLight) {
  const int K = 9;
  std::vector<float> M(K * K, 0.0f);
  for (int j = 0; j < K; ++j) M[j * K + j] = 1.0f;
  const std::vector<double> L = ramp_light(K);
  std::vector<double> out(K * 3, 0.0);
  parts::glossy_apply(M.data(), K, L.data(), out.data());
  for (int i = 0; i < 3 * K; ++i) EXPECT_EQ(out[i], L[i]) << i;
}

TEST(GlossyApply, SingleEntryPicksRowFromColumn) {
  // M = e_j e_kᵀ: out row j = light row k, every other row 0. A transposed product (column-
  // major reading) puts light row j into out row k instead.
  const int K = 16;
  const std::vector<double> L = ramp_light(K);
  for (const auto& [j, k] : std::vector<std::pair<int, int>>{{0, 5}, {7, 2}, {15, 15}, {3, 12}}) {
    std::vector<float> M(K * K, 0.0f);
    M[j * K + k] = 2.0f;
    std::vector<double> out(K * 3, 0.0);
    parts::glossy_apply(M.data(), K, L.data(), out.data());
    for (int r = 0; r < K; ++r)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(out[r * 3 + c], r == j ? 2.0 * L[k * 3 + c] : 0.0) << j << "," << k;
  }
}

TEST(GlossyApply, NonSymmetricMatrixMatchesTheDefinition) {
  // Integer-valued entries and light: every product and sum is exact in double, so the
  // expected value (long double loop over the definition) must match exactly.
  const int K = 25;
  std::vector<float> M(K * K);
  for (int j = 0; j < K; ++j)
    for (int k = 0; k < K; ++k) M[j * K + k] = float((j * 7 + k * 3) % 11) - 5.0f + (j > k ? 1 : 0);
  std::vector<double> L(K * 3);
  for (int i = 0; i < 3 * K; ++i) L[i] = double((i * 5) % 9) - 4.0;
  std::vector<double> out(K * 3, 0.0);
  parts::glossy_apply(M.data(), K, L.data(), out.data());
  for (int j = 0; j < K; ++j)
    for (int c = 0; c < 3; ++c) {
      long double e = 0;
      for (int k = 0; k < K; ++k) e += (long double)M[j * K + k] * L[k * 3 + c];
      EXPECT_EQ(out[j * 3 + c], double(e)) << j << " " << c;
    }
}

TEST(GlossyApply, RealMatrixUnderConstantLight) {
  // A constant light (only L_00) makes L' = M·l the first column of M times L_00.
  const SampleSet s = make_sample_set(3, 1024, 9);
  TransferVertex v;
  v.normal = glm::normalize(glm::dvec3(0.4, 0.8, -0.2));
  const int K = s.coeffs;
  std::vector<double> Md(K * K);
  glossy_matrix_unshadowed(v, s, Md.data());
  const std::vector<float> M(Md.begin(), Md.end());
  std::vector<double> L(K * 3, 0.0);
  L[0] = 1.5, L[1] = 0.75, L[2] = 0.25;
  std::vector<double> out(K * 3, 0.0);
  parts::glossy_apply(M.data(), K, L.data(), out.data());
  for (int j = 0; j < K; ++j)
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(out[j * 3 + c], double(M[j * K]) * L[c]) << j;
  // M_00 = ∫ cos/(4π) = 1/4: L'_00 = L_00/4 within the sampler's error (1e-3, ~100x margin).
  EXPECT_NEAR(out[0], 1.5 / 4, 1.5e-3);
}

}  // namespace
}  // namespace prt
