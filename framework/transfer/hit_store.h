// prtlab/transfer/hit_store.h — the hit records of interreflection, chunk by chunk, in bounded
// memory.
//
// The shadowed pass of an interreflected run traces closest hits; every bounce is a gather over
// them (transfer_solver.h). A hit record is what the gather needs of one blocked ray:
//     triangle (4 B), barycentrics u, v (4 B each, Embree's floats, kept bit for bit),
//     sample index (2 B when the sample set has ≤ 65,536 directions, else 4 B)
// so 14 B a record at the usual sample counts (16 B before: an AoS struct padded, in one
// std::vector per vertex, whose growth left up to 2x capacity unused).
//
// Layout. Vertices are grouped in blocks of kBlockVertices (the solver's parallel batch) and
// blocks in chunks of chunk_vertices (a multiple of kBlockVertices, sized by the precompute
// from a memory budget: precompute/memory_plan.h). One block is one allocation of 32-bit words:
//     [n_vertices] [start: n_vertices + 1 record offsets] [triangle × H] [u × H] [v × H]
//     [sample × H]
// (the sample indices packed two to a word when they are 2 B). A block's words are the same in
// memory and in the spill file, so a chunk read back is one read and its blocks are views.
//
// Where the records live:
//   one chunk (the scene fits the budget)   in memory, as the shadowed pass wrote them;
//   several chunks                           each chunk written to a scratch file as soon as
//                                            its shadowed pass ends, and freed; each bounce
//                                            reads the chunks back one at a time.
// So at most one chunk's records are in memory at once. The scratch file is anonymous
// (O_TMPFILE in the scratch directory, or created and unlinked at once where the filesystem
// lacks O_TMPFILE): it has no name in any directory, so it can never become part of a
// published generation (prtdir/prt_dir.h) and the kernel frees it when the store is destroyed,
// the process exits or is killed. Spilling rather than re-tracing: a bounce that traced its
// closest hits again would cost a shadowed pass with hits (≈ 1.5–2x the shadowed pass,
// `prtlab bench scale` reports it as retrace_seconds) against the ≤ 0.25 target for a whole
// bounce; writing and reading the records back costs the file's size at disk or page-cache
// speed (spill_write_seconds / spill_read_seconds in the same benchmark).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace prt {

/// Bytes of one hit record for a sample set of `samples` directions (14 or 16).
size_t hit_record_bytes(size_t samples);

/// An upper bound of the bytes one vertex's records take: every one of the `samples` rays
/// blocked (only those above the horizon are traced: about half), plus its block offset.
size_t hit_bytes_bound_per_vertex(size_t samples);

/// A read-only view of one block (see the layout above).
class HitBlockView {
 public:
  HitBlockView() = default;
  HitBlockView(const uint32_t* words, bool wide_samples);
  size_t vertices() const { return n_vertices_; }
  /// Records of the block's i-th vertex: [begin(i), end(i)).
  uint32_t begin(size_t i) const { return start_[i]; }
  uint32_t end(size_t i) const { return start_[i + 1]; }
  uint32_t triangle(size_t r) const { return tri_[r]; }
  // The words are uint32_t objects: floats and 16-bit indices are read with memcpy (one load
  // once optimised), not through a float* or uint16_t* cast, which strict aliasing makes
  // undefined (and which -O2 may reorder against the writes).
  float u(size_t r) const { return load<float>(u_ + r); }
  float v(size_t r) const { return load<float>(v_ + r); }
  uint32_t sample(size_t r) const {
    if (wide_) return sample32_[r];
    return load<uint16_t>(reinterpret_cast<const unsigned char*>(sample32_) + 2 * r);
  }

 private:
  /// The T stored at p, by bytes.
  template <typename T, typename P>
  static T load(const P* p) {
    T x;
    std::memcpy(&x, p, sizeof x);
    return x;
  }

  const uint32_t* start_ = nullptr;
  size_t n_vertices_ = 0;
  const uint32_t* tri_ = nullptr;
  const uint32_t* u_ = nullptr;
  const uint32_t* v_ = nullptr;
  const uint32_t* sample32_ = nullptr;
  bool wide_ = false;
};

/// Builds one block: counts first (add_vertex with each vertex's hit count), then allocate(),
/// then set() every record, vertex after vertex. The words go to HitStore::put.
class HitBlockWriter {
 public:
  HitBlockWriter(size_t vertices, size_t samples);
  /// Records for the next vertex (in block order).
  void count(size_t hits);
  void allocate();
  /// Record r (0-based over the whole block, in vertex order).
  void set(size_t r, uint32_t sample, uint32_t triangle, float u, float v);
  std::vector<uint32_t> take() { return std::move(words_); }

 private:
  size_t n_vertices_, counted_ = 0, hits_ = 0;
  bool wide_;
  std::vector<uint32_t> words_;
};

class HitStore {
 public:
  static constexpr size_t kBlockVertices = 16;

  HitStore() = default;
  ~HitStore();
  HitStore(const HitStore&) = delete;
  HitStore& operator=(const HitStore&) = delete;

  /// Drops every record and lays out `vertices` vertices in chunks of chunk_vertices (rounded
  /// up to a multiple of kBlockVertices; 0: one chunk). scratch_dir: where the spill file of a
  /// store with several chunks is opened ("" → the system temporary directory).
  void reset(size_t vertices, size_t chunk_vertices, size_t samples,
             const std::string& scratch_dir);
  void clear();

  size_t chunk_count() const { return chunks_.size(); }
  size_t chunk_begin(size_t c) const { return c * chunk_vertices_; }
  size_t chunk_end(size_t c) const;
  size_t chunk_blocks(size_t c) const;
  bool spills() const { return chunks_.size() > 1; }

  /// Stores chunk c's blocks (chunk_blocks(c) of them, in vertex order, from HitBlockWriter).
  /// With several chunks they are appended to the spill file and freed. Throws
  /// std::runtime_error naming the scratch directory when the file cannot be written.
  void put(size_t c, std::vector<std::vector<uint32_t>> blocks);

  /// The blocks of one chunk: views into the store (one chunk) or, spilled, into `data`, which
  /// holds the chunk's part of the scratch file mapped read-only (mmap, MAP_POPULATE), or, where
  /// mapping fails, a buffer it was read into. Mapped, the records are the page cache's own
  /// pages: a read into a fresh buffer zero-filled and faulted in the chunk's pages and then
  /// copied them: 0.6–0.7 s a 300 MB chunk, against 0.05–0.07 s mapped (bench scale, 100k
  /// vertices, --memory-budget 800M: 2 spilled chunks, 4 reads; load 5.5–7). Reading chunk c also
  /// asks the kernel to read ahead chunk c + 1 (chunk 0 after the last: the next bounce starts
  /// there), so a file that fell out of the page cache is read while chunk c is gathered. The views
  /// last as long as the Chunk. The trap a mapping brings: a page the disk fails to read is a
  /// SIGBUS where the records are used, not an error here; the file is this store's own and
  /// unlinked, so only a failing disk could cause one.
  struct Chunk {
    std::vector<HitBlockView> blocks;
    std::shared_ptr<const void> data;
  };
  Chunk get(size_t c) const;

  bool empty() const { return chunks_.empty(); }
  uint64_t records() const { return records_; }
  /// Bytes of all records (what one chunk in memory would have taken) and the largest chunk's.
  uint64_t bytes() const { return bytes_; }
  uint64_t max_chunk_bytes() const { return max_chunk_bytes_; }
  /// Seconds spent writing / reading the spill file (0 without one).
  double write_seconds() const { return write_seconds_; }
  double read_seconds() const { return read_seconds_; }

 private:
  struct ChunkRecord {
    std::vector<std::vector<uint32_t>> blocks;  ///< in memory (one chunk only)
    uint64_t file_offset = 0;                   ///< in bytes, spilled chunks
    std::vector<uint64_t> block_offset;         ///< in words from the chunk's start, + the end
  };
  void open_spill();

  size_t vertices_ = 0, chunk_vertices_ = 0, samples_ = 0;
  std::string scratch_dir_;
  std::vector<ChunkRecord> chunks_;
  int fd_ = -1;
  uint64_t file_size_ = 0, records_ = 0, bytes_ = 0, max_chunk_bytes_ = 0;
  double write_seconds_ = 0;
  mutable double read_seconds_ = 0;
};

}  // namespace prt
