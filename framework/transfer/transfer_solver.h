// prtlab/transfer/transfer_solver.h — per-vertex transfer over a mesh, calling the lesson.
//
// The solver owns the loop the student never writes: for every vertex, in parallel
// (prt::parallel_for, deterministic: each vertex's result depends only on its inputs),
//   1. shadowed / interreflected: trace the rays of a batch of vertices first — only samples
//      with n·ω > 0, from Visibility::vertex_origin (p + δ·n + δ·t̂, visibility.h), written
//      straight into Embree's ray layout in a buffer each thread reuses, in the order below —
//      then
//   2. call the lesson function for each vertex of the batch, and
//   3. check its output: a NaN or Inf raises NumericError naming the stage, vertex and
//      coefficient ("transfer_shadowed: vertex 12, coefficient 3 is NaN").
//
// Vertex order. The passes work through the vertices in Z-order of their positions
// (vertex_order.h, morton_order; computed once, in the constructor): position p of the order is
// vertex order[p], batches, parallel chunks and hit-record blocks and chunks are runs of
// consecutive positions. A batch is then a compact patch of the surface whatever the mesh's own
// vertex order, and the next batch lies beside it. set_vertex_order(VertexOrder::Mesh) works in
// mesh order instead (the same bits: tested). Errors still name the vertex by its mesh index.
// `bench scale`, order 2, 1024 samples, 1M vertices (grids stored row by row), CPU, two runs each
// against mesh order at load 4-8: shadowed pass 136-165 -> 113-116 ns per ray, a bounce 96-125 ->
// 81-91 ns per blocked ray; at 100k no change beyond the noise (docs/report.md, "Vertex order").
//
// Ray order. A batch is kBatchVertices = 16 consecutive positions of the vertex order (one
// block of hit records, hit_store.h), traced as one stream sample by sample: for ω_0, the rays
// of the batch's vertices with n·ω_0 > 0 in batch order, then for ω_1, … Embree cuts an
// incoherent stream into packets of 8 consecutive rays (visibility.h), so a packet is ~8 nearly
// parallel rays from neighbouring vertices and consecutive packets (the next vertices, the next
// stratified direction) walk the same BVH nodes, in cache. Vertex by vertex (each vertex's rays
// fanning over its hemisphere, consecutive packets in different parts of the BVH) cost more per
// ray, more so once the BVH leaves the L3. `prtlab bench scale`, order 2, 1024 samples, CPU ns per
// ray of the shadowed pass: 176 → 136 at 100k vertices, 307 → 186 at 1M (docs/report.md, "Cost
// against size"). The generator: per sample a 16-bit mask of the batch's vertices above the
// horizon (normals in registers), the rays written from the masks' set bits, and each result
// read back through its [vertex][sample] slot. It replaced a per-sample compaction through
// byte arrays that reloaded every operand from memory (perf, `bench transfer`: 8.4% of the
// process's samples, now 2.3%; the read-back 3.1%, now 1.1%);
// `bench scale`, 100k vertices, order 2, 1024 samples, CPU ns per ray, alternating, load
// 2.8–3.9: 94.8 / 104.8 → 79.5 / 72.8 (raw Embree 69–76: shadowed ÷ raw 0.72 / 0.74 → 0.90 /
// 0.93); at 1M, one run each, load 1.8–1.9: 136.0 → 116.2 (0.80 → 1.04). Tried and dropped:
// batches of 32 and 64 vertices (no faster than 16 in `bench transfer`), Embree's COHERENT
// flag on the new order (about 2x slower), generating, tracing and reading back each batch in
// pieces of kStreamChunk rays so they stay in the L2 (same packets; 76.7 / 86.3 / 77.1 ns per
// ray against 71.4 / 78.7 / 75.7 for the whole batch, alternating, load 2.4–4.2: no gain).
// No bit changes:
// each vertex gets the same rays and, from them, the same flags and hit records in sample
// order (Embree's results for a ray do not depend on its packet mates here: tested against
// single rays, transfer_test.cpp).
//
// Interreflection (lesson.h): the shadowed pass, when asked to keep hits, traces closest hits
// (rtcIntersect1M) instead of occlusion and stores, per vertex, the occluded samples' triangle
// and barycentrics. Bounce b is then a gather over those stored hits (no new rays):
//   T^b(x) = lesson.transfer_bounce(x, hits(x), T^{b−1})      [Sloan02, §5]
// A gather costs two dependent loads per blocked ray at random places of the mesh (the hit
// triangle's indices, then its vertices' rows of T^{b−1}); TransferField::interpolate is
// inline (lesson.h) and the solver prefetches the next vertices' triangles and rows while the
// lesson sums the current one, which changes no bit of the result. What is left is mostly the
// lesson's (docs/report.md, "Where the bounces go"): on `bench transfer` the framework's scatter
// and prefetches are ~14% of a bounce, and with every row in L1 a bounce would still cost 0.24 of
// the shadowed pass; other prefetch distances and localities measured no better.
// Memory: 14 bytes per occluded ray (hit_store.h) — for 100k vertices × 1024 samples with a
// third of the traced rays blocked, about 0.24 GB, 2.4 GB at 1M. With set_memory() the vertices
// are worked through in chunks and, past one chunk, each chunk's records go to an anonymous
// scratch file (hit_store.h), so one chunk's records are in memory at a time. Chunks change
// nothing in the results: every vertex's rays, records and sums are the same, bit for bit.
//
// Arrays are row-major [vertex][coefficient], double; the driver writes float32 files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/progress.h"
#include "mesh/mesh.h"
#include "transfer/hit_store.h"
#include "transfer/lesson_table.h"
#include "visibility/visibility.h"

namespace prt {

/// How the solver bounds the memory of its hit records (precompute/memory_plan.h sizes it).
struct SolverMemory {
  size_t chunk_vertices = 0;  ///< vertices per chunk (a multiple of 16); 0: one chunk
  std::string scratch_dir;    ///< where a spill file opens ("": the system temporary directory)
};

class TransferSolver {
 public:
  /// albedo: ρ per vertex (mesh.vertex_count() entries, in [0, 1)). vis: needed by shadowed()
  /// and bounce(), may be null for unshadowed-only runs. Everything referenced must outlive
  /// the solver. progress: how each pass reports on stderr (core/progress.h; off by default).
  TransferSolver(const Mesh& mesh, std::vector<double> albedo, const SampleSet& samples,
                 const Visibility* vis, ProgressOptions progress = {});

  size_t vertex_count() const { return mesh_.vertex_count(); }
  /// Applies to the next shadowed(…, keep_hits = true).
  void set_memory(const SolverMemory& memory) { memory_ = memory; }
  int coeffs() const { return samples_.coeffs; }

  /// lesson.transfer_unshadowed at every vertex.
  std::vector<double> unshadowed(const Lesson& lesson) const;

  /// Traces every vertex's upper-hemisphere samples and calls lesson.transfer_shadowed per
  /// vertex. keep_hits: store the hit records for bounce(). (With --inputs-from, the driver
  /// passes a replay lesson whose transfer_shadowed serves the given bounce 0.)
  std::vector<double> shadowed(const Lesson& lesson, bool keep_hits);

  /// One bounce from the previous one (V × coeffs). Precondition: shadowed(…, keep_hits=true)
  /// ran. stage names the output in errors ("bounce_2").
  std::vector<double> bounce(const Lesson& lesson, const std::vector<double>& prev,
                             const std::string& stage) const;

  bool has_hits() const { return !hits_.empty(); }
  /// The hit records of the last shadowed(…, keep_hits = true): counts, bytes, chunks, spill.
  const HitStore& hits() const { return hits_; }
  uint64_t rays_traced() const { return rays_traced_; }
  uint64_t rays_occluded() const { return rays_occluded_; }

  /// The vertex as the lesson sees it (unit normal in double, its albedo).
  TransferVertex vertex(size_t v) const;
  /// The rays the shadowed pass traces for vertex v (the samples with n·ω > 0, in sample
  /// order), appended to rays; their sample indices to sample_index. The slow, obvious path the
  /// batched generator is tested against (transfer_test.cpp).
  void vertex_rays(size_t v, std::vector<VisRay>& rays, std::vector<uint32_t>& sample_index) const;
  /// Vertices per batch of shadowed(): one stream of rays, traced in the order above.
  static constexpr size_t kBatchVertices = HitStore::kBlockVertices;

  /// The order the passes work through the vertices in ("Vertex order" above).
  enum class VertexOrder { Spatial, Mesh };
  /// Applies to the following passes (drops kept hit records). Default: Spatial.
  void set_vertex_order(VertexOrder order);
  /// Position p → vertex index: a permutation of [0, vertex_count()).
  const std::vector<uint32_t>& vertex_order() const { return order_; }

  /// The rays of the batch of positions [b, e) of vertex_order() (b a multiple of
  /// kBatchVertices, e − b ≤ it) in the order shadowed() traces them ("Ray order" above), in
  /// Embree's layout (visibility.h EmbreeRay: Embree's coordinates, tnear 0, tfar +inf, the mask
  /// all ones; per vertex the rays of vertex_rays(), bit for bit); returns their count. rays needs
  /// room for (e − b) · samples.count() entries. What shadowed() traces; `prtlab bench` builds its
  /// raw-Embree rays with it.
  size_t batch_rays_embree(size_t b, size_t e, EmbreeRay* rays) const;

 private:
  const Mesh& mesh_;
  std::vector<double> albedo_;
  const SampleSet& samples_;
  const Visibility* vis_;
  ProgressOptions progress_;
  SolverMemory memory_;
  // The sample directions as the ray generator reads them: dir_x_/y_/z_ in double for the
  // n·ω > 0 test (the same products and sum as glm::dot), sample_rays_ as the ray Embree gets
  // (direction cast to float, tfar +inf, origin still 0: filled per vertex).
  std::vector<double> dir_x_, dir_y_, dir_z_;
  std::vector<EmbreeRay> sample_rays_;
  std::vector<uint32_t> order_;  ///< vertex_order()
  HitStore hits_;                ///< when kept, by position in order_
  uint64_t rays_traced_ = 0, rays_occluded_ = 0;
};

/// Throws NumericError(stage, "vertex V, coefficient K is NaN|Inf") for the first non-finite
/// entry of values[0..n) (treated as rows of `coeffs`).
void check_finite(const std::string& stage, const double* values, size_t n, int coeffs,
                  size_t first_row = 0);

}  // namespace prt
