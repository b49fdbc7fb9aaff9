#include "transfer/hit_store.h"

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <sys/mman.h>
#include <unistd.h>

#include "core/error.h"

namespace prt {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool wide(size_t samples) { return samples > 65536; }

/// Words of the sample-index array for h records.
size_t sample_words(size_t h, bool wide_samples) { return wide_samples ? h : (h + 1) / 2; }

size_t block_words(size_t n_vertices, size_t h, bool wide_samples) {
  return 1 + (n_vertices + 1) + 3 * h + sample_words(h, wide_samples);
}

[[noreturn]] void fail(const std::string& dir, const std::string& what) {
  throw std::runtime_error("interreflection hit records: cannot " + what + " the scratch file in " +
                           dir + ": " + std::strerror(errno) +
                           " (a smaller --memory-budget does not help; free space there, or a "
                           "larger budget keeps the records in memory)");
}

}  // namespace

size_t hit_record_bytes(size_t samples) { return wide(samples) ? 16 : 14; }

size_t hit_bytes_bound_per_vertex(size_t samples) {
  return samples * hit_record_bytes(samples) + sizeof(uint32_t);
}

// ---- blocks -------------------------------------------------------------------------------------

HitBlockView::HitBlockView(const uint32_t* words, bool wide_samples) : wide_(wide_samples) {
  n_vertices_ = words[0];
  start_ = words + 1;
  const size_t h = start_[n_vertices_];
  tri_ = start_ + n_vertices_ + 1;
  u_ = tri_ + h;
  v_ = u_ + h;
  sample32_ = tri_ + 3 * h;
}

HitBlockWriter::HitBlockWriter(size_t vertices, size_t samples)
    : n_vertices_(vertices), wide_(wide(samples)) {
  words_.assign(1 + vertices + 1, 0);
  words_[0] = static_cast<uint32_t>(vertices);
}

void HitBlockWriter::count(size_t hits) {
  PRT_ASSERT(counted_ < n_vertices_, "one count per vertex of the block");
  hits_ += hits;
  words_[1 + ++counted_] = static_cast<uint32_t>(hits_);
}

void HitBlockWriter::allocate() {
  PRT_ASSERT(counted_ == n_vertices_, "every vertex counted before allocate()");
  words_.resize(block_words(n_vertices_, hits_, wide_), 0);
}

void HitBlockWriter::set(size_t r, uint32_t sample, uint32_t triangle, float u, float v) {
  uint32_t* tri = words_.data() + 1 + n_vertices_ + 1;
  tri[r] = triangle;
  std::memcpy(tri + hits_ + r, &u, 4);
  std::memcpy(tri + 2 * hits_ + r, &v, 4);
  uint32_t* s = tri + 3 * hits_;
  if (wide_) {
    s[r] = sample;
  } else {
    const uint16_t s16 = static_cast<uint16_t>(sample);
    std::memcpy(reinterpret_cast<unsigned char*>(s) + 2 * r, &s16, 2);
  }
}

// ---- the store ----------------------------------------------------------------------------------

HitStore::~HitStore() { clear(); }

void HitStore::clear() {
  chunks_.clear();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  file_size_ = records_ = bytes_ = max_chunk_bytes_ = 0;
  write_seconds_ = read_seconds_ = 0;
}

void HitStore::reset(size_t vertices, size_t chunk_vertices, size_t samples,
                     const std::string& scratch_dir) {
  clear();
  vertices_ = vertices;
  samples_ = samples;
  scratch_dir_ = scratch_dir;
  if (chunk_vertices == 0 || chunk_vertices > vertices) chunk_vertices = vertices;
  chunk_vertices = (chunk_vertices + kBlockVertices - 1) / kBlockVertices * kBlockVertices;
  chunk_vertices_ = std::max(chunk_vertices, kBlockVertices);
  chunks_.resize((vertices + chunk_vertices_ - 1) / chunk_vertices_);
}

size_t HitStore::chunk_end(size_t c) const {
  return std::min(vertices_, (c + 1) * chunk_vertices_);
}

size_t HitStore::chunk_blocks(size_t c) const {
  return (chunk_end(c) - chunk_begin(c) + kBlockVertices - 1) / kBlockVertices;
}

void HitStore::open_spill() {
  std::string dir =
      scratch_dir_.empty() ? std::filesystem::temp_directory_path().string() : scratch_dir_;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  scratch_dir_ = dir;
#ifdef O_TMPFILE
  fd_ = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
#endif
  if (fd_ < 0) {  // no O_TMPFILE here: a named file, unlinked before anything is written to it
    std::string path = dir + "/.prtlab-hits-XXXXXX";
    fd_ = ::mkstemp(path.data());
    if (fd_ < 0) fail(dir, "create");
    ::unlink(path.c_str());
  }
}

void HitStore::put(size_t c, std::vector<std::vector<uint32_t>> blocks) {
  PRT_ASSERT(c < chunks_.size() && blocks.size() == chunk_blocks(c), "one block per 16 vertices");
  ChunkRecord& rec = chunks_[c];
  rec.block_offset.assign(1, 0);
  for (const auto& b : blocks) {
    rec.block_offset.push_back(rec.block_offset.back() + b.size());
    const HitBlockView view(b.data(), wide(samples_));
    records_ += view.end(view.vertices() - 1);
  }
  const uint64_t chunk_bytes = rec.block_offset.back() * sizeof(uint32_t);
  bytes_ += chunk_bytes;
  max_chunk_bytes_ = std::max(max_chunk_bytes_, chunk_bytes);
  if (!spills()) {
    rec.blocks = std::move(blocks);
    return;
  }
  const auto t0 = Clock::now();
  if (fd_ < 0) open_spill();
  rec.file_offset = file_size_;
  for (const auto& b : blocks) {
    const char* p = reinterpret_cast<const char*>(b.data());
    size_t left = b.size() * sizeof(uint32_t);
    while (left > 0) {
      const ssize_t n = ::pwrite(fd_, p, left, static_cast<off_t>(file_size_));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail(scratch_dir_, "write");
      p += n, left -= static_cast<size_t>(n), file_size_ += static_cast<uint64_t>(n);
    }
  }
  write_seconds_ += since(t0);
}

HitStore::Chunk HitStore::get(size_t c) const {
  PRT_ASSERT(c < chunks_.size() && !chunks_[c].block_offset.empty(), "the chunk was put()");
  const ChunkRecord& rec = chunks_[c];
  Chunk out;
  const uint32_t* base = nullptr;
  if (!spills()) {
    for (const auto& b : rec.blocks) out.blocks.emplace_back(b.data(), wide(samples_));
    return out;
  }
  const auto t0 = Clock::now();
  const size_t words = rec.block_offset.back(), bytes = words * sizeof(uint32_t);
  // mmap needs a page-aligned file offset; the chunk starts `lead` bytes into its first page.
  const uint64_t page = static_cast<uint64_t>(::sysconf(_SC_PAGESIZE));
  const uint64_t at = rec.file_offset / page * page, lead = rec.file_offset - at;
  void* m = ::mmap(nullptr, lead + bytes, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd_,
                   static_cast<off_t>(at));
  if (m != MAP_FAILED) {
    out.data = std::shared_ptr<const void>(
        m, [n = lead + bytes](const void* q) { ::munmap(const_cast<void*>(q), n); });
    base = reinterpret_cast<const uint32_t*>(static_cast<const char*>(m) + lead);
  } else {  // e.g. a filesystem without mmap: read it
    auto buffer = std::make_shared<std::vector<uint32_t>>(words);
    char* p = reinterpret_cast<char*>(buffer->data());
    size_t left = bytes;
    uint64_t from = rec.file_offset;
    while (left > 0) {
      const ssize_t n = ::pread(fd_, p, left, static_cast<off_t>(from));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail(scratch_dir_, "read back");
      p += n, left -= static_cast<size_t>(n), from += static_cast<uint64_t>(n);
    }
    base = buffer->data();
    out.data = std::move(buffer);
  }
  for (size_t b = 0; b + 1 < rec.block_offset.size(); ++b)
    out.blocks.emplace_back(base + rec.block_offset[b], wide(samples_));
  const ChunkRecord& next = chunks_[(c + 1) % chunks_.size()];
  if (!next.block_offset.empty())  // a hint: whether it is taken changes no value
    ::posix_fadvise(fd_, static_cast<off_t>(next.file_offset),
                    static_cast<off_t>(next.block_offset.back() * sizeof(uint32_t)),
                    POSIX_FADV_WILLNEED);
  read_seconds_ += since(t0);
  return out;
}

}  // namespace prt
