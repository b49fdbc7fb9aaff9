// Tests of the transfer module on its own: TransferField::interpolate, the stage checks, the hit
// store, and the solver's batched ray order against single rays.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/procedural_mesh.h"
#include "sampling/sample_set.h"
#include "transfer/hit_store.h"
#include "transfer/lesson.h"
#include "transfer/lesson_guard.h"
#include "transfer/lesson_table.h"
#include "transfer/light.h"
#include "transfer/light_rotation.h"
#include "transfer/transfer_solver.h"
#include "visibility/visibility.h"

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

// The shadowed pass traces a batch's rays sample by sample across its vertices
// (transfer_solver.h, "Ray order") and hands each result back to its vertex and sample. Checked
// against an independent path: every vertex's own rays (vertex_rays(), in sample order) traced
// one at a time (Visibility::occluded / intersect), on a mesh of many batches (and a short last
// one). The flags the lesson sees and the hit records a bounce sees must be those rays'
// results, bit for bit; a result given to the wrong vertex or sample fails here.
TEST(TransferSolver, BatchedRaysMatchSingleRaysPerVertexAndSample) {
  const Mesh mesh = make_open_box_with_object(2.0, 10, 0.5, 20, 10);
  const size_t nv = mesh.vertex_count(), batch = TransferSolver::kBatchVertices;
  ASSERT_GT(nv, 8 * batch);
  ASSERT_NE(nv % batch, 0u);  // a short last batch
  const SampleSet samples = make_sample_set(1, 256, 3);
  const size_t ns = samples.count();
  const Visibility vis(mesh);
  TransferSolver solver(mesh, std::vector<double>(nv, 0.5), samples, &vis);

  // What the lesson is given, per vertex and sample.
  std::vector<uint8_t> seen_occluded(nv * ns, 2), seen_hit_occluded(nv * ns, 2);
  std::vector<SampleHit> seen_hits(nv * ns);
  Lesson recorder;
  recorder.name = "recorder";
  recorder.transfer_shadowed = [&](const TransferVertex& v, const SampleSet& s,
                                   const VertexVisibility& vv, double* out) {
    std::copy(vv.occluded, vv.occluded + s.count(), &seen_occluded[v.index * ns]);
    std::fill(out, out + s.coeffs, 0.0);
  };
  recorder.transfer_bounce = [&](const TransferVertex& v, const SampleSet& s,
                                 const VertexVisibility& vv, const TransferField&, double* out) {
    std::copy(vv.occluded, vv.occluded + s.count(), &seen_hit_occluded[v.index * ns]);
    std::copy(vv.hits, vv.hits + s.count(), &seen_hits[v.index * ns]);
    std::fill(out, out + s.coeffs, 0.0);
  };
  solver.shadowed(recorder, false);
  const std::vector<uint8_t> occlusion_pass = seen_occluded;
  const std::vector<double> prev = solver.shadowed(recorder, true);
  solver.bounce(recorder, prev, "bounce_1");

  auto bits = [](float f) {
    uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    return b;
  };
  size_t traced = 0, blocked = 0, failures = 0;
  for (size_t v = 0; v < nv && failures < 10; ++v) {
    std::vector<VisRay> rays;
    std::vector<uint32_t> index;
    solver.vertex_rays(v, rays, index);
    std::vector<uint8_t> expect_occluded(ns, 0);
    std::vector<SampleHit> expect_hits(ns);
    for (size_t r = 0; r < rays.size(); ++r) {
      expect_occluded[index[r]] = vis.occluded(rays[r]) ? 1 : 0;
      const VisHit h = vis.intersect(rays[r]);
      if (h.triangle != UINT32_MAX) expect_hits[index[r]] = SampleHit{h.triangle, h.u, h.v};
    }
    traced += rays.size();
    for (size_t i = 0; i < ns; ++i) {
      const size_t k = v * ns + i;
      const SampleHit& e = expect_hits[i];
      const SampleHit& g = seen_hits[k];
      const bool hit = e.triangle != UINT32_MAX;
      blocked += expect_occluded[i];
      const bool ok = occlusion_pass[k] == expect_occluded[i] &&
                      seen_occluded[k] == (hit ? 1 : 0) && seen_hit_occluded[k] == (hit ? 1 : 0) &&
                      g.triangle == e.triangle && bits(g.u) == bits(e.u) && bits(g.v) == bits(e.v);
      if (!ok && failures++ < 10)
        ADD_FAILURE() << "vertex " << v << ", sample " << i << ": occluded "
                      << int(occlusion_pass[k]) << " (single ray " << int(expect_occluded[i])
                      << "), hit triangle " << g.triangle << " u " << g.u << " v " << g.v
                      << " (single ray " << e.triangle << " u " << e.u << " v " << e.v << ")";
    }
  }
  EXPECT_EQ(solver.rays_traced(), traced);
  // The scene shadows a fair share of the rays, so the comparison is not trivially all zeros.
  EXPECT_GT(blocked, traced / 10);
  EXPECT_LT(blocked, traced * 9 / 10);
}

// `prtlab bench` builds its raw-Embree rays with batch_rays_embree: per batch (16 positions of
// vertex_order()), the rays of vertex_rays() for the batch's vertices (converted as Visibility
// converts a VisRay: origin minus embree_origin(), both cast to float), sample by sample and,
// within a sample, in batch order — the order transfer_solver.h documents.
TEST(TransferSolver, BatchRaysAreTheVertexRaysSampleBySample) {
  const Mesh mesh = make_open_box_with_object(2.0, 6, 0.5, 12, 6);
  const size_t nv = mesh.vertex_count(), batch = TransferSolver::kBatchVertices;
  const SampleSet samples = make_sample_set(1, 128, 5);
  const size_t ns = samples.count();
  const Visibility vis(mesh);
  const TransferSolver solver(mesh, std::vector<double>(nv, 0.5), samples, &vis);
  auto as_float = [](const glm::dvec3& p) {
    return glm::vec3(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
  };
  std::vector<EmbreeRay> rays(batch * ns);
  const std::vector<uint32_t>& order = solver.vertex_order();
  for (size_t b = 0; b < nv; b += batch) {
    const size_t e = std::min(nv, b + batch);
    // Expected: (sample, position) pairs in that order, with their floats.
    std::vector<std::pair<uint32_t, size_t>> expect;
    for (size_t p = b; p < e; ++p) {
      std::vector<VisRay> vr;
      std::vector<uint32_t> index;
      solver.vertex_rays(order[p], vr, index);
      for (uint32_t i : index) expect.emplace_back(i, p);
    }
    std::sort(expect.begin(), expect.end());
    const size_t m = solver.batch_rays_embree(b, e, rays.data());
    ASSERT_EQ(m, expect.size()) << "batch at " << b;
    for (size_t r = 0; r < m; ++r) {
      const size_t i = expect[r].first, v = order[expect[r].second];
      const glm::vec3 o = as_float(vis.vertex_origin(v) - vis.embree_origin());
      const glm::vec3 d = as_float(samples.dirs[i]);
      const EmbreeRay& g = rays[r];
      ASSERT_TRUE(g.org_x == o.x && g.org_y == o.y && g.org_z == o.z && g.dir_x == d.x &&
                  g.dir_y == d.y && g.dir_z == d.z && g.tnear == 0.0f && std::isinf(g.tfar))
          << "batch at " << b << ", ray " << r << ": expected vertex " << v << ", sample " << i;
    }
  }
}

// Band 0 does not rotate: a lesson that changes out[0] is told so (once), and the rotated light
// keeps in[0]; bands 1-2 are the lesson's. Found by a student walk-through: a lesson whose band
// 0 was negated scored full marks without a word.
TEST(LightRotation, ALessonThatChangesBand0IsWarnedOnce) {
  Lesson lesson;
  lesson.name = "band0";
  lesson.rotate_sh_bands12 = [](const glm::dmat3&, const double* in, double* out) {
    for (int k = 0; k < 9; ++k) out[k] = in[k];
    out[0] = -in[0];
  };
  std::vector<double> in(9 * 3), out(9 * 3);
  for (size_t i = 0; i < in.size(); ++i) in[i] = 0.1 * double(i + 1);
  testing::internal::CaptureStderr();
  rotate_light_rgb(lesson, glm::dmat3(1.0), 2, in.data(), out.data());
  rotate_light_rgb(lesson, glm::dmat3(1.0), 2, in.data(), out.data());
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("band 0 does not rotate"), std::string::npos) << err;
  EXPECT_EQ(err.find("band 0", err.find("band 0") + 1), std::string::npos) << "twice: " << err;
  for (size_t i = 0; i < in.size(); ++i) EXPECT_EQ(out[i], in[i]) << i;
}

// Found by the student5 walk-through of a release: a project_light reading y.at(coeffs) made
// `prtlab project` print "internal error: vector::_M_range_check: ..." (exit 3, "a bug in
// prtlab"), naming no function. Guarded, it names the part, the lesson and the exception.
TEST(LessonGuard, AnExceptionLeavingAPartNamesThePart) {
  Lesson fake;
  fake.name = "student";
  fake.project_light = [](const EnvMap&, int, double*) {
    std::vector<double> y(9);
    (void)y.at(9);
  };
  fake.transfer_unshadowed = [](const TransferVertex&, const SampleSet&, double*) {
    throw NumericError("transfer_unshadowed", "vertex 3, coefficient 1 is NaN");
  };
  const Lesson guarded = guard_parts(fake);
  try {
    const EnvMap env = EnvMap::latlong(2, 1, std::vector<float>(6, 1.0f), "test");
    guarded.project_light(env, 2, nullptr);
    FAIL() << "no exception";
  } catch (const LessonError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("project_light (the student lesson's code) threw std::out_of_range: "),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("_M_range_check"), std::string::npos) << what;
  }
  // prt's own errors already say what is wrong: they pass unchanged
  EXPECT_THROW(guarded.transfer_unshadowed(TransferVertex{}, SampleSet{}, nullptr), NumericError);
  EXPECT_FALSE(guarded.transfer_bounce);  // an empty part stays empty (require_part names it)
}

// The student5 walk-through: a NaN of project_light read "light: coefficient 0, channel R is
// NaN", the stage's name, not the student's function's.
TEST(LightStage, ANonFiniteLightNamesProjectLight) {
  Lesson fake;
  fake.name = "student";
  fake.project_light = [](const EnvMap&, int, double* out) { out[4] = std::nan(""); };
  const EnvMap env = EnvMap::latlong(2, 1, std::vector<float>(6, 1.0f), "test");
  try {
    compute_light(fake, env, 2);
    FAIL() << "no exception";
  } catch (const NumericError& e) {
    EXPECT_NE(std::string(e.what()).find("coefficient 1, channel G is NaN (written by the "
                                         "lesson's project_light)"),
              std::string::npos)
        << e.what();
  }
}

// The student5 walk-through: a project_light looping k <= coeffs wrote 3 doubles past the end of
// its out array (heap memory) and scored full marks. The guard names the first entry written.
TEST(LightStage, AWritePastTheEndOfOutIsNamed) {
  Lesson fake;
  fake.name = "student";
  fake.project_light = [](const EnvMap&, int order, double* out) {
    const int coeffs = (order + 1) * (order + 1);
    for (int k = 0; k <= coeffs; ++k)
      for (int c = 0; c < 3; ++c) out[k * 3 + c] += 1.0;
  };
  const EnvMap env = EnvMap::latlong(2, 1, std::vector<float>(6, 1.0f), "test");
  try {
    compute_light(fake, env, 2);
    FAIL() << "no exception";
  } catch (const LessonError& e) {
    EXPECT_NE(std::string(e.what()).find("project_light (the student lesson's code) wrote past "
                                         "the end of out: out[27] changed, and out has 27 entries"),
              std::string::npos)
        << e.what();
  }
  fake.project_light = [](const EnvMap&, int, double* out) { out[26] = 1.0; };  // the last one
  EXPECT_EQ(compute_light(fake, env, 2).size(), 27u);
}

// The student5 walk-through: transfer_unshadowed looping k <= samples.coeffs wrote into the next
// vertex's row (its coefficient 0 about doubled, a race between threads, and past the array at
// the last vertex). Each vertex's row is guarded now; a part that stays in its row is unchanged.
TEST(TransferSolver, AWritePastAVertexsRowIsNamed) {
  const Mesh mesh = make_open_box_with_object(2.0, 4, 0.5, 8, 4);
  const size_t nv = mesh.vertex_count();
  const SampleSet samples = make_sample_set(1, 64, 3);
  const TransferSolver solver(mesh, std::vector<double>(nv, 0.5), samples, nullptr);
  Lesson fake;
  fake.name = "student";
  fake.transfer_unshadowed = [](const TransferVertex& v, const SampleSet& s, double* out) {
    for (int k = 0; k < s.coeffs; ++k) out[k] = static_cast<double>(v.index * 10 + k);
  };
  const std::vector<double> ok = solver.unshadowed(fake);
  ASSERT_EQ(ok.size(), nv * 4);
  EXPECT_EQ(ok[3 * 4 + 2], 32.0);
  fake.transfer_unshadowed = [](const TransferVertex& v, const SampleSet& s, double* out) {
    for (int k = 0; k <= s.coeffs; ++k) out[k] += 1.0;
  };
  try {
    solver.unshadowed(fake);
    FAIL() << "no exception";
  } catch (const LessonError& e) {
    EXPECT_NE(std::string(e.what()).find("transfer_unshadowed (the student lesson's code) wrote "
                                         "past the end of out at vertex "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(": out[4] changed, and out has 4 entries (out[k] with "
                                         "k < samples.coeffs = 4)"),
              std::string::npos)
        << e.what();
  }
}

// Part 6 the same way: out[9] written (a band loop one k too far) was a write past a stack array.
TEST(LightRotation, AWritePastOut8IsNamed) {
  Lesson lesson;
  lesson.name = "student";
  lesson.rotate_sh_bands12 = [](const glm::dmat3&, const double* in, double* out) {
    for (int k = 0; k <= 9; ++k) out[k] = k < 9 ? in[k] : 0.0;
  };
  std::vector<double> in(9 * 3, 0.5), out(9 * 3);
  try {
    rotate_light_rgb(lesson, glm::dmat3(1.0), 2, in.data(), out.data());
    FAIL() << "no exception";
  } catch (const LessonError& e) {
    EXPECT_NE(std::string(e.what()).find("rotate_sh_bands12 (the student lesson's code) wrote past "
                                         "the end of out: out[9] changed, and out has 9 entries"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace prt
