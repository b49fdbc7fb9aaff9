// Tests of the transfer module on its own: TransferField::interpolate and the stage checks.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "transfer/hit_store.h"
#include "transfer/lesson.h"
#include "transfer/transfer_solver.h"

namespace prt {
namespace {

TEST(TransferField, InterpolatesWithEmbreeBarycentrics) {
  const std::vector<uint32_t> indices = {0, 1, 2, 2, 1, 3};
  const std::vector<double> t = {1, 10, 2, 20, 3, 30, 4, 40};  // 4 vertices × 2 coefficients
  TransferField f(indices, t, 2);
  double out[2];
  f.interpolate(SampleHit{1, 0.25f, 0.5f}, out);  // (1−u−v)·T2 + u·T1 + v·T3
  EXPECT_DOUBLE_EQ(out[0], 0.25 * 3 + 0.25 * 2 + 0.5 * 4);
  EXPECT_DOUBLE_EQ(out[1], 0.25 * 30 + 0.25 * 20 + 0.5 * 40);
}

// interpolate() is inline in the lesson's code now; its checks must still stop a lesson that
// interpolates an escaped ray or a triangle the mesh does not have, naming what was wrong.
TEST(TransferFieldDeathTest, RefusesAnEscapedRayAndATriangleOutOfRange) {
  const std::vector<uint32_t> indices = {0, 1, 2, 2, 1, 3};
  const std::vector<double> t(8, 1.0);
  const TransferField f(indices, t, 2);
  double out[2];
  EXPECT_DEATH(f.interpolate(SampleHit{}, out), "ray escaped");
  EXPECT_DEATH(f.interpolate(SampleHit{2, 0.f, 0.f}, out),
               "triangle 2 out of range \\(2 triangles\\)");
}

TEST(CheckFinite, NamesStageVertexAndCoefficient) {
  std::vector<double> v(4 * 9, 0.0);
  v[2 * 9 + 5] = INFINITY;
  try {
    check_finite("transfer_shadowed", v.data(), v.size(), 9, 100);
    FAIL();
  } catch (const NumericError& e) {
    EXPECT_STREQ(e.what(), "transfer_shadowed: vertex 102, coefficient 5 is Inf");
  }
}

// The hit store round trip, in memory (one chunk) and through the spill file (several), for
// 2-byte and 4-byte sample indices: every record comes back at its vertex, bit for bit.
void check_store_round_trip(size_t samples, size_t chunk_vertices) {
  const size_t nv = 100;
  auto hits_of = [](size_t v) { return (v * 7) % 5; };  // 0..4 records, some vertices none
  auto sample_of = [&](size_t v, size_t k) {
    return static_cast<uint32_t>((v * 131 + k * 17) % samples);
  };
  HitStore store;
  store.reset(nv, chunk_vertices, samples, "");
  for (size_t c = 0; c < store.chunk_count(); ++c) {
    std::vector<std::vector<uint32_t>> blocks;
    for (size_t b0 = store.chunk_begin(c); b0 < store.chunk_end(c);
         b0 += HitStore::kBlockVertices) {
      const size_t b1 = std::min(store.chunk_end(c), b0 + HitStore::kBlockVertices);
      HitBlockWriter w(b1 - b0, samples);
      for (size_t v = b0; v < b1; ++v) w.count(hits_of(v));
      w.allocate();
      size_t r = 0;
      for (size_t v = b0; v < b1; ++v)
        for (size_t k = 0; k < hits_of(v); ++k)
          w.set(r++, sample_of(v, k), static_cast<uint32_t>(v * 10 + k), 0.1f * k, 1.0f / (v + 1));
      blocks.push_back(w.take());
    }
    store.put(c, std::move(blocks));
  }
  EXPECT_EQ(store.spills(), store.chunk_count() > 1);
  size_t total = 0;
  for (size_t c = 0; c < store.chunk_count(); ++c) {
    const HitStore::Chunk chunk = store.get(c);
    for (size_t v = store.chunk_begin(c); v < store.chunk_end(c); ++v) {
      const size_t rel = v - store.chunk_begin(c);
      const HitBlockView& b = chunk.blocks[rel / HitStore::kBlockVertices];
      const size_t i = rel % HitStore::kBlockVertices;
      ASSERT_EQ(b.end(i) - b.begin(i), hits_of(v)) << "vertex " << v;
      for (uint32_t r = b.begin(i), k = 0; r < b.end(i); ++r, ++k) {
        EXPECT_EQ(b.sample(r), sample_of(v, k));
        EXPECT_EQ(b.triangle(r), v * 10 + k);
        EXPECT_EQ(b.u(r), 0.1f * k);
        EXPECT_EQ(b.v(r), 1.0f / (v + 1));
        ++total;
      }
    }
  }
  EXPECT_EQ(total, store.records());
}

TEST(HitStore, RoundTripInMemoryAndSpilled) {
  check_store_round_trip(1024, 0);     // one chunk, 2-byte samples
  check_store_round_trip(1024, 32);    // 4 chunks (the last short), spilled
  check_store_round_trip(100000, 48);  // 4-byte samples, spilled
  EXPECT_EQ(hit_record_bytes(65536), 14u);
  EXPECT_EQ(hit_record_bytes(65537), 16u);
}

}  // namespace
}  // namespace prt
