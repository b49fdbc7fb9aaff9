#include "transfer/transfer_solver.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "sh/sh.h"

namespace prt {
namespace {

// Vertices per parallel_for chunk: ~16 × 512 rays per stream call keeps Embree busy while the
// chunks stay small enough to balance two to sixteen threads.
// A batch is one block of hit records (hit_store.h).
constexpr size_t kVertexChunk = HitStore::kBlockVertices;

/// The sample directions in the layouts the ray generator reads (TransferSolver members).
struct SampleDirs {
  const double *x, *y, *z;  ///< for the n·ω > 0 test
  const EmbreeRay* rays;    ///< per sample: the ray with its direction, origin 0
  size_t count;
};

inline EmbreeRay& ray_of(EmbreeRay& r) { return r; }
inline EmbreeRay& ray_of(EmbreeRayHit& r) {
  r.geom_id = r.prim_id = r.inst_id = UINT32_MAX;  // "no hit yet", as rtcIntersect1M expects
  return r.ray;
}

/// Writes the rays of the samples with n·ω > 0 (in sample order) from origin o (Embree's
/// coordinates) into rays[0..m) and their sample indices into index[0..m); returns m.
/// Two passes: (1) branch-free compaction of the indices — every index is written at slot m
/// and m advances only when n·ω > 0, so the ~50% unpredictable horizon test costs no
/// mispredictions (index needs d.count entries); (2) each kept ray copied from its sample's
/// template with the origin set. Measured: one fused pass spent ~8% of the shadowed pass on
/// stores whose address waited on the test. The test is glm::dot's sum, (n.x·x + n.y·y) + n.z·z
/// in double, and the floats are the casts fill_ray makes (visibility.cpp): the rays are the
/// ones a VisRay from vertex_rays() becomes, bit for bit.
template <typename Ray>
size_t emit_vertex_rays(const SampleDirs& d, const glm::dvec3& n, const glm::vec3& o, Ray* rays,
                        uint32_t* index) {
  size_t m = 0;
  for (size_t i = 0; i < d.count; ++i) {
    index[m] = static_cast<uint32_t>(i);
    const double cos_theta = n.x * d.x[i] + n.y * d.y[i] + n.z * d.z[i];
    m += cos_theta <= 0.0 ? 0 : 1;
  }
  for (size_t r = 0; r < m; ++r) {
    EmbreeRay& ray = ray_of(rays[r]);
    ray = d.rays[index[r]];
    ray.org_x = o.x;
    ray.org_y = o.y;
    ray.org_z = o.z;
  }
  return m;
}

/// Prefetches for the bounce gathers (TransferSolver::bounce). The lesson's
/// prev.interpolate(hit) loads the hit triangle's three vertex indices, then those vertices'
/// rows of T^{b−1}: two dependent loads, both at random places of arrays larger than the L2
/// cache (7 MB of rows at 100k vertices, order 2; 72 MB at 1M). Unprefetched, ~80% of a bounce
/// was interpolate(), most of it waiting on those two misses (perf annotate). The framework
/// knows every vertex's hit triangles before the lesson runs, so it asks for them ahead: the
/// triangles' indices two vertices ahead, then (those indices in cache by then) the rows one
/// vertex ahead. Prefetches change no value: the results are the same bits.
class GatherPrefetch {
 public:
  GatherPrefetch(const std::vector<uint32_t>& indices, const std::vector<double>& rows,
                 size_t coeffs)
      : indices_(indices.data()),
        rows_(reinterpret_cast<const char*>(rows.data())),
        row_bytes_(coeffs * sizeof(double)) {}

  /// The index triples of the hit triangles of block vertex i.
  void triangles(const HitBlockView& block, size_t i) const {
    for (uint32_t r = block.begin(i); r < block.end(i); ++r)
      __builtin_prefetch(indices_ + 3 * static_cast<size_t>(block.triangle(r)));
  }
  /// The rows of T^{b−1} of those triangles' vertices (every cache line a row touches).
  void rows(const HitBlockView& block, size_t i) const {
    for (uint32_t r = block.begin(i); r < block.end(i); ++r) {
      const uint32_t* t = indices_ + 3 * static_cast<size_t>(block.triangle(r));
      for (int k = 0; k < 3; ++k) {
        const char* row = rows_ + static_cast<size_t>(t[k]) * row_bytes_;
        for (size_t o = 0; o < row_bytes_; o += kLine) __builtin_prefetch(row + o);
        __builtin_prefetch(row + row_bytes_ - 1);
      }
    }
  }

 private:
  static constexpr size_t kLine = 64;
  const uint32_t* indices_;
  const char* rows_;
  size_t row_bytes_;
};

/// What one thread of shadowed() reuses from batch to batch (no allocation per batch).
struct ShadowScratch {
  std::vector<EmbreeRay> rays;         ///< occlusion pass
  std::vector<EmbreeRayHit> ray_hits;  ///< closest-hit pass (keep_hits)
  std::vector<uint32_t> index;         ///< sample index of each ray
  std::vector<size_t> start;           ///< first ray of each vertex of the batch, + the end
  std::vector<uint8_t> occluded;       ///< per sample, all 0 between vertices
};

}  // namespace

void check_finite(const std::string& stage, const double* values, size_t n, int coeffs,
                  size_t first_row) {
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(values[i])) continue;
    const size_t row = first_row + i / static_cast<size_t>(coeffs);
    const size_t k = i % static_cast<size_t>(coeffs);
    throw NumericError(stage, "vertex " + std::to_string(row) + ", coefficient " +
                                  std::to_string(k) + " is " +
                                  (std::isnan(values[i]) ? "NaN" : "Inf"));
  }
}

TransferSolver::TransferSolver(const Mesh& mesh, std::vector<double> albedo,
                               const SampleSet& samples, const Visibility* vis,
                               ProgressOptions progress)
    : mesh_(mesh), albedo_(std::move(albedo)), samples_(samples), vis_(vis), progress_(progress) {
  PRT_ASSERT(albedo_.size() == mesh.vertex_count(), "one albedo per vertex");
  PRT_ASSERT(mesh.normals.size() == mesh.vertex_count(), "one normal per vertex");
  PRT_ASSERT(samples.coeffs == sh_count(samples.order) &&
                 samples.sh.size() == samples.count() * static_cast<size_t>(samples.coeffs),
             "consistent SampleSet");
  const size_t ns = samples.count();
  dir_x_.resize(ns);
  dir_y_.resize(ns);
  dir_z_.resize(ns);
  sample_rays_.resize(ns);
  for (size_t i = 0; i < ns; ++i) {
    const glm::dvec3& d = samples.dirs[i];
    dir_x_[i] = d.x, dir_y_[i] = d.y, dir_z_[i] = d.z;
    EmbreeRay& r = sample_rays_[i];
    r.org_x = r.org_y = r.org_z = 0.0f;
    r.tnear = 0.0f;
    r.dir_x = static_cast<float>(d.x);
    r.dir_y = static_cast<float>(d.y);
    r.dir_z = static_cast<float>(d.z);
    r.time = 0.0f;
    r.tfar = std::numeric_limits<float>::infinity();
    r.mask = 0xFFFFFFFFu;
    r.id = 0;
    r.flags = 0;
  }
}

TransferVertex TransferSolver::vertex(size_t v) const {
  TransferVertex tv;
  tv.index = v;
  tv.position = glm::dvec3(mesh_.positions[v]);
  // Mesh normals are unit in float; renormalising in double removes their 1e-7 error.
  tv.normal = glm::normalize(glm::dvec3(mesh_.normals[v]));
  tv.albedo = albedo_[v];
  return tv;
}

void TransferSolver::vertex_rays(size_t v, std::vector<VisRay>& rays,
                                 std::vector<uint32_t>& sample_index) const {
  const glm::dvec3 n = glm::normalize(glm::dvec3(mesh_.normals[v]));
  const glm::dvec3 origin = vis_->vertex_origin(v);
  for (size_t i = 0; i < samples_.count(); ++i) {
    if (glm::dot(n, samples_.dirs[i]) <= 0.0) continue;
    rays.push_back({origin, samples_.dirs[i], 1e30});
    sample_index.push_back(static_cast<uint32_t>(i));
  }
}

size_t TransferSolver::vertex_rays_embree(size_t v, EmbreeRay* rays, uint32_t* sample_index) const {
  const SampleDirs d{dir_x_.data(), dir_y_.data(), dir_z_.data(), sample_rays_.data(),
                     samples_.count()};
  return emit_vertex_rays(d, glm::normalize(glm::dvec3(mesh_.normals[v])),
                          vis_->vertex_origin_embree(v), rays, sample_index);
}

std::vector<double> TransferSolver::unshadowed(const Lesson& lesson) const {
  require_part(lesson, lesson.transfer_unshadowed, "transfer_unshadowed");
  const size_t nv = vertex_count(), nc = static_cast<size_t>(coeffs());
  std::vector<double> out(nv * nc, 0.0);
  Progress progress(progress_, "transfer_unshadowed", nv);
  parallel_for(nv, kVertexChunk, [&](size_t b, size_t e, int) {
    for (size_t v = b; v < e; ++v) lesson.transfer_unshadowed(vertex(v), samples_, &out[v * nc]);
    check_finite("transfer_unshadowed", &out[b * nc], (e - b) * nc, coeffs(), b);
    progress.add(e - b);
  });
  return out;
}

std::vector<double> TransferSolver::shadowed(const Lesson& lesson, bool keep_hits) {
  PRT_ASSERT(vis_ != nullptr, "shadowed transfer needs a Visibility");
  require_part(lesson, lesson.transfer_shadowed, "transfer_shadowed");
  const size_t nv = vertex_count(), nc = static_cast<size_t>(coeffs()), ns = samples_.count();
  std::vector<double> out(nv * nc, 0.0);
  hits_.clear();
  if (keep_hits) hits_.reset(nv, memory_.chunk_vertices, ns, memory_.scratch_dir);
  std::atomic<uint64_t> traced{0}, blocked{0};
  Progress progress(progress_, "transfer_shadowed", nv);

  const SampleDirs dirs{dir_x_.data(), dir_y_.data(), dir_z_.data(), sample_rays_.data(), ns};
  std::vector<ShadowScratch> scratch(static_cast<size_t>(num_threads()));
  // One chunk of vertices at a time (hit_store.h); without hit records, all in one.
  const size_t chunks = keep_hits ? hits_.chunk_count() : 1;
  for (size_t c = 0; c < chunks; ++c) {
    const size_t c0 = keep_hits ? hits_.chunk_begin(c) : 0,
                 c1 = keep_hits ? hits_.chunk_end(c) : nv;
    std::vector<std::vector<uint32_t>> blocks(keep_hits ? hits_.chunk_blocks(c) : 0);
    parallel_for(c1 - c0, kVertexChunk, [&](size_t bb, size_t be, int thread) {
      const size_t b = c0 + bb, e = c0 + be;
      ShadowScratch& s = scratch[static_cast<size_t>(thread)];
      if (s.start.empty()) {  // this thread's first batch: room for kVertexChunk vertices
        const size_t room = kVertexChunk * ns;
        (keep_hits ? s.ray_hits.resize(room) : s.rays.resize(room));
        s.index.resize(room);
        s.start.resize(kVertexChunk + 1);
        s.occluded.assign(ns, 0);
      }
      // 1. All rays of the batch, in Embree's layout, in one stream.
      size_t n_rays = 0;
      for (size_t v = b; v < e; ++v) {
        s.start[v - b] = n_rays;
        const glm::dvec3 n = glm::normalize(glm::dvec3(mesh_.normals[v]));
        const glm::vec3 o = vis_->vertex_origin_embree(v);
        n_rays +=
            keep_hits
                ? emit_vertex_rays(dirs, n, o, s.ray_hits.data() + n_rays, s.index.data() + n_rays)
                : emit_vertex_rays(dirs, n, o, s.rays.data() + n_rays, s.index.data() + n_rays);
      }
      s.start[e - b] = n_rays;
      if (keep_hits)
        vis_->intersect_embree(s.ray_hits.data(), n_rays);
      else
        vis_->occlude_embree(s.rays.data(), n_rays);

      // 2. The hit records of the batch: one block, sized exactly (counted first).
      uint64_t n_blocked = 0;
      if (keep_hits) {
        HitBlockWriter block(e - b, ns);
        for (size_t v = b; v < e; ++v) {
          size_t h = 0;
          for (size_t r = s.start[v - b]; r < s.start[v - b + 1]; ++r)
            h += s.ray_hits[r].geom_id != UINT32_MAX;
          block.count(h);
        }
        block.allocate();
        for (size_t r = 0; r < n_rays; ++r) {
          const EmbreeRayHit& h = s.ray_hits[r];
          if (h.geom_id == UINT32_MAX) continue;
          block.set(n_blocked++, s.index[r], h.prim_id, h.u, h.v);
        }
        blocks[bb / kVertexChunk] = block.take();
      }

      // 3. The lesson, vertex by vertex, on per-sample flags (zero below the horizon).
      for (size_t v = b; v < e; ++v) {
        const size_t r0 = s.start[v - b], r1 = s.start[v - b + 1];
        if (keep_hits) {
          for (size_t r = r0; r < r1; ++r)
            s.occluded[s.index[r]] = s.ray_hits[r].geom_id != UINT32_MAX;
        } else {
          for (size_t r = r0; r < r1; ++r) {
            const uint8_t blocked = s.rays[r].tfar < 0.0f ? 1 : 0;  // Embree's −inf marker
            s.occluded[s.index[r]] = blocked;
            n_blocked += blocked;
          }
        }
        const VertexVisibility vis{s.occluded.data(), nullptr};
        lesson.transfer_shadowed(vertex(v), samples_, vis, &out[v * nc]);
        for (size_t r = r0; r < r1; ++r) s.occluded[s.index[r]] = 0;
      }
      check_finite("transfer_shadowed", &out[b * nc], (e - b) * nc, coeffs(), b);
      traced += n_rays;
      blocked += n_blocked;
      progress.add(e - b);
    });
    if (keep_hits) hits_.put(c, std::move(blocks));
  }
  rays_traced_ = traced;
  rays_occluded_ = blocked;
  return out;
}

std::vector<double> TransferSolver::bounce(const Lesson& lesson, const std::vector<double>& prev,
                                           const std::string& stage) const {
  PRT_ASSERT(has_hits(), "bounce() needs shadowed(…, keep_hits = true) first");
  require_part(lesson, lesson.transfer_bounce, "transfer_bounce");
  const size_t nv = vertex_count(), nc = static_cast<size_t>(coeffs()), ns = samples_.count();
  PRT_ASSERT(prev.size() == nv * nc, "previous bounce has V × coeffs entries");
  std::vector<double> out(nv * nc, 0.0);
  const TransferField field(mesh_.indices, prev, coeffs());
  const GatherPrefetch prefetch(mesh_.indices, prev, nc);
  Progress progress(progress_, stage, nv);

  for (size_t c = 0; c < hits_.chunk_count(); ++c) {
    const size_t c0 = hits_.chunk_begin(c), c1 = hits_.chunk_end(c);
    const HitStore::Chunk chunk = hits_.get(c);  // read back from the scratch file if spilled
    parallel_for(c1 - c0, kVertexChunk, [&](size_t bb, size_t be, int) {
      const size_t b = c0 + bb, e = c0 + be;
      const HitBlockView& block = chunk.blocks[bb / kVertexChunk];
      std::vector<uint8_t> occluded(ns, 0);
      std::vector<SampleHit> hits(ns);
      const size_t n = e - b;
      for (size_t i = 0; i < std::min<size_t>(2, n); ++i) prefetch.triangles(block, i);
      prefetch.rows(block, 0);
      for (size_t v = b; v < e; ++v) {
        if (v - b + 2 < n) prefetch.triangles(block, v - b + 2);
        if (v - b + 1 < n) prefetch.rows(block, v - b + 1);
        const uint32_t r0 = block.begin(v - b), r1 = block.end(v - b);
        for (uint32_t r = r0; r < r1; ++r) {
          const uint32_t i = block.sample(r);
          occluded[i] = 1;
          hits[i] = SampleHit{block.triangle(r), block.u(r), block.v(r)};
        }
        VertexVisibility vis{occluded.data(), hits.data()};
        lesson.transfer_bounce(vertex(v), samples_, vis, field, &out[v * nc]);
        for (uint32_t r = r0; r < r1; ++r) {
          const uint32_t i = block.sample(r);
          occluded[i] = 0;
          hits[i] = SampleHit{};
        }
      }
      check_finite(stage, &out[b * nc], (e - b) * nc, coeffs(), b);
      progress.add(e - b);
    });
  }
  return out;
}

}  // namespace prt
