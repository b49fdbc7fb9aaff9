#include "transfer/transfer_solver.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "sh/sh.h"
#include "transfer/gather_prefetch.h"
#include "transfer/out_guard.h"
#include "transfer/vertex_order.h"

namespace prt {
namespace {

// Vertices per parallel_for chunk, one batch (one traced stream): ~16 × 512 rays per stream
// keeps Embree busy while the chunks stay small enough to balance two to sixteen threads.
// A batch is one block of hit records (hit_store.h). Measured (`bench transfer`, CPU seconds,
// load ~7): batches of 32 and 64 vertices traced no faster (transfer_solver.h, "Ray order").
constexpr size_t kVertexChunk = TransferSolver::kBatchVertices;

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

/// Ray r of a batch: its sample's template with the origin set. The floats are the casts
/// fill_ray makes (visibility.cpp): the ray a VisRay from vertex_rays() becomes, bit for bit.
template <typename Ray>
void set_ray(const SampleDirs& d, size_t sample, const glm::vec3& o, Ray& out) {
  EmbreeRay& ray = ray_of(out);
  ray = d.rays[sample];
  ray.org_x = o.x;
  ray.org_y = o.y;
  ray.org_z = o.z;
}

/// A batch's trace order (transfer_solver.h, "Ray order"), as the ray generator walks it: per
/// sample, which of the batch's vertices see it above their horizon (bit k: its k-th vertex).
/// Sample i's rays are its set bits in batch order, after the rays of samples 0 … i−1.
struct BatchOrder {
  static_assert(TransferSolver::kBatchVertices == 16, "one bit per batch vertex in a uint16_t");
  std::vector<uint16_t> above;  ///< per sample
  glm::vec3 origin[16];         ///< per batch vertex: vertex_origin_embree
  size_t rays = 0;              ///< the batch's ray count (set bits of `above`)

  /// Fills the order of the batch of vertices verts[0 … nb) (nb ≤ 16). The horizon test is
  /// vertex_rays()'s n·ω > 0 with glm::dot's sum, (n.x·x + n.y·y) + n.z·z in double, so both
  /// generators keep the same samples bit for bit (NaN counts as above, as there). The normals sit
  /// in local arrays (a batch slot past e has n = 0: below every horizon, and masked off anyway):
  /// the compiler keeps them in registers across the 16 tests of a sample — read through a struct
  /// beside byte stores it reloaded every one (perf annotate: most of the generator).
  void fill(const SampleDirs& d, const Mesh& mesh, const Visibility& vis, const uint32_t* verts,
            size_t nb) {
    double nx[16] = {}, ny[16] = {}, nz[16] = {};
    for (size_t k = 0; k < nb; ++k) {
      const glm::dvec3 n = glm::normalize(glm::dvec3(mesh.normals[verts[k]]));
      nx[k] = n.x, ny[k] = n.y, nz[k] = n.z;
      origin[k] = vis.vertex_origin_embree(verts[k]);
    }
    const unsigned valid = nb >= 16 ? 0xFFFFu : (1u << nb) - 1u;
    above.resize(d.count);
    size_t m = 0;
    for (size_t i = 0; i < d.count; ++i) {
      const double x = d.x[i], y = d.y[i], z = d.z[i];
      unsigned bits = 0;
      for (unsigned k = 0; k < 16; ++k) {
        const double cos_theta = nx[k] * x + ny[k] * y + nz[k] * z;
        bits |= (cos_theta <= 0.0 ? 0u : 1u) << k;
      }
      bits &= valid;
      above[i] = static_cast<uint16_t>(bits);
      m += static_cast<size_t>(std::popcount(bits));
    }
    rays = m;
  }
};

/// The batch's rays in trace order, from its order; slot[j] = batch vertex · samples + sample
/// of ray j: where its result goes in the [vertex][sample] flags. Returns the count (o.rays).
template <typename Ray>
size_t emit_rays(const SampleDirs& d, const BatchOrder& o, Ray* rays, uint32_t* slot) {
  size_t n = 0;
  for (size_t i = 0; i < d.count; ++i)
    for (unsigned left = o.above[i]; left != 0; left &= left - 1) {
      const unsigned k = static_cast<unsigned>(std::countr_zero(left));
      set_ray(d, i, o.origin[k], rays[n]);
      slot[n++] = static_cast<uint32_t>(k * d.count + i);
    }
  return n;
}

/// What one thread of shadowed() reuses from batch to batch (no allocation per batch).
struct ShadowScratch {
  BatchOrder order;                    ///< the batch's trace order
  std::vector<EmbreeRay> rays;         ///< occlusion pass, in trace order
  std::vector<EmbreeRayHit> ray_hits;  ///< closest-hit pass (keep_hits), in trace order
  std::vector<uint32_t> slot;          ///< per ray: where its result goes
  std::vector<uint8_t> occluded;       ///< [batch vertex][sample] flags, 0 below the horizon
  std::vector<SampleHit> hits;         ///< [batch vertex][sample], where occluded (keep_hits)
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
  set_vertex_order(VertexOrder::Spatial);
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

void TransferSolver::set_vertex_order(VertexOrder order) {
  order_.resize(vertex_count());
  if (order == VertexOrder::Spatial && vertex_count() > kBatchVertices) {
    order_ = morton_order(mesh_.positions);
  } else {
    for (size_t p = 0; p < order_.size(); ++p) order_[p] = static_cast<uint32_t>(p);
  }
  hits_.clear();  // records are kept by position in the order: stale now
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

size_t TransferSolver::batch_rays_embree(size_t b, size_t e, EmbreeRay* rays) const {
  PRT_ASSERT(e > b && e - b <= kVertexChunk, "one batch");
  const SampleDirs d{dir_x_.data(), dir_y_.data(), dir_z_.data(), sample_rays_.data(),
                     samples_.count()};
  BatchOrder order;
  order.fill(d, mesh_, *vis_, order_.data() + b, e - b);
  std::vector<uint32_t> slot(order.rays);
  return emit_rays(d, order, rays, slot.data());
}

std::vector<double> TransferSolver::unshadowed(const Lesson& lesson) const {
  require_part(lesson, lesson.transfer_unshadowed, "transfer_unshadowed");
  const size_t nv = vertex_count(), nc = static_cast<size_t>(coeffs());
  std::vector<double> out(nv * nc, 0.0);
  Progress progress(progress_, "transfer_unshadowed", nv);
  parallel_for(nv, kVertexChunk, [&](size_t b, size_t e, int) {
    GuardedOut row(nc);
    for (size_t v = b; v < e; ++v) {
      lesson.transfer_unshadowed(vertex(v), samples_, row.reset());
      keep_vertex_row(row, "transfer_unshadowed", lesson.name, v, &out[v * nc]);
    }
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
      const size_t b = c0 + bb, e = c0 + be, nb = e - b;
      ShadowScratch& s = scratch[static_cast<size_t>(thread)];
      if (s.slot.empty()) {  // this thread's first batch: room for kVertexChunk vertices
        (keep_hits ? s.ray_hits.resize(kVertexChunk * ns) : s.rays.resize(kVertexChunk * ns));
        s.slot.resize(kVertexChunk * ns);
        s.occluded.resize(kVertexChunk * ns);
        if (keep_hits) s.hits.resize(kVertexChunk * ns);
      }
      // 1. All rays of the batch, in Embree's layout, in trace order, in one stream; then each
      //    result to its [vertex][sample] flag (and hit record).
      const uint32_t* verts = order_.data() + b;  // the batch's vertices ("Vertex order")
      s.order.fill(dirs, mesh_, *vis_, verts, nb);
      uint8_t* occ = s.occluded.data();
      const uint32_t* slot = s.slot.data();
      std::fill(occ, occ + nb * ns, uint8_t{0});
      uint64_t n_blocked = 0;
      size_t n_rays = 0;
      if (keep_hits) {
        EmbreeRayHit* rays = s.ray_hits.data();
        SampleHit* hit = s.hits.data();
        n_rays = emit_rays(dirs, s.order, rays, s.slot.data());
        vis_->intersect_embree(rays, n_rays);
        for (size_t j = 0; j < n_rays; ++j) {
          const EmbreeRayHit& h = rays[j];
          if (h.geom_id == UINT32_MAX) continue;
          occ[slot[j]] = 1;
          hit[slot[j]] = SampleHit{h.prim_id, h.u, h.v};
          ++n_blocked;
        }
      } else {
        EmbreeRay* rays = s.rays.data();
        n_rays = emit_rays(dirs, s.order, rays, s.slot.data());
        vis_->occlude_embree(rays, n_rays);
        for (size_t j = 0; j < n_rays; ++j) {
          const uint8_t blocked = rays[j].tfar < 0.0f ? 1 : 0;  // −inf: occluded
          occ[slot[j]] = blocked;
          n_blocked += blocked;
        }
      }

      // 2. The hit records of the batch (one block, sized exactly: counted first), each
      //    vertex's in sample order.
      if (keep_hits) {
        HitBlockWriter block(nb, ns);
        for (size_t k = 0; k < nb; ++k) {
          const uint8_t* row = occ + k * ns;
          block.count(static_cast<size_t>(std::count(row, row + ns, uint8_t{1})));
        }
        block.allocate();
        size_t r = 0;
        for (size_t k = 0; k < nb; ++k) {
          const uint8_t* row = occ + k * ns;
          const SampleHit* hit = s.hits.data() + k * ns;
          for (size_t i = 0; i < ns; ++i)
            if (row[i])
              block.set(r++, static_cast<uint32_t>(i), hit[i].triangle, hit[i].u, hit[i].v);
        }
        blocks[bb / kVertexChunk] = block.take();
      }

      // 3. The lesson, vertex by vertex, on its row of flags.
      GuardedOut row(nc);
      for (size_t k = 0; k < nb; ++k) {
        const size_t v = verts[k];
        const VertexVisibility vis{occ + k * ns, nullptr};
        lesson.transfer_shadowed(vertex(v), samples_, vis, row.reset());
        keep_vertex_row(row, "transfer_shadowed", lesson.name, v, &out[v * nc]);
        check_finite("transfer_shadowed", &out[v * nc], nc, coeffs(), v);
      }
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
      GuardedOut row(nc);
      const size_t n = e - b;
      for (size_t i = 0; i < std::min<size_t>(2, n); ++i) prefetch.triangles(block, i);
      prefetch.rows(block, 0);
      for (size_t k = 0; k < n; ++k) {
        const size_t v = order_[b + k];
        if (k + 2 < n) prefetch.triangles(block, k + 2);
        if (k + 1 < n) prefetch.rows(block, k + 1);
        const uint32_t r0 = block.begin(k), r1 = block.end(k);
        for (uint32_t r = r0; r < r1; ++r) {
          const uint32_t i = block.sample(r);
          occluded[i] = 1;
          hits[i] = SampleHit{block.triangle(r), block.u(r), block.v(r)};
        }
        VertexVisibility vis{occluded.data(), hits.data()};
        lesson.transfer_bounce(vertex(v), samples_, vis, field, row.reset());
        keep_vertex_row(row, "transfer_bounce", lesson.name, v, &out[v * nc]);
        check_finite(stage, &out[v * nc], nc, coeffs(), v);
        for (uint32_t r = r0; r < r1; ++r) {
          const uint32_t i = block.sample(r);
          occluded[i] = 0;
          hits[i] = SampleHit{};
        }
      }
      progress.add(e - b);
    });
  }
  return out;
}

}  // namespace prt
