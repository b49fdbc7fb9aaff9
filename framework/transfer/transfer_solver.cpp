#include "transfer/transfer_solver.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "core/parallel.h"

namespace prt {
namespace {

// Vertices per parallel_for chunk: ~16 × 512 rays per stream call keeps Embree busy while the
// chunks stay small enough to balance two to sixteen threads.
constexpr size_t kVertexChunk = 16;

/// Prints "prtlab: <stage>: 30% (300/1000 vertices)" each time another tenth is done.
class Progress {
 public:
  Progress(const ProgressOptions& o, std::string stage, size_t total)
      : enabled_(o.enabled && total > 0), stage_(std::move(stage)), total_(total) {}
  void add(size_t n) {
    if (!enabled_) return;
    size_t done = done_ += n;
    int tenth = static_cast<int>(10 * done / total_);
    int prev = printed_.load();
    while (tenth > prev && !printed_.compare_exchange_weak(prev, tenth)) {
    }
    if (tenth > prev) {
      std::lock_guard<std::mutex> lock(mutex_);
      std::fprintf(stderr, "prtlab: %s: %d%% (%zu/%zu vertices)\n", stage_.c_str(), tenth * 10,
                   done, total_);
      std::fflush(stderr);
    }
  }

 private:
  bool enabled_;
  std::string stage_;
  size_t total_;
  std::atomic<size_t> done_{0};
  std::atomic<int> printed_{0};
  std::mutex mutex_;
};

template <typename F>
void require(F* fn, const char* name) {
  if (!fn) throw std::runtime_error(std::string("the lesson library does not provide ") + name);
}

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
  PRT_ASSERT(samples.coeffs == (samples.order + 1) * (samples.order + 1) &&
                 samples.sh.size() == samples.count() * static_cast<size_t>(samples.coeffs),
             "consistent SampleSet");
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

std::vector<double> TransferSolver::unshadowed(const Lesson& lesson) const {
  require(lesson.transfer_unshadowed, "transfer_unshadowed");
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

std::vector<double> TransferSolver::shadowed(const Lesson& lesson, bool keep_hits,
                                             bool call_lesson) {
  PRT_ASSERT(vis_ != nullptr, "shadowed transfer needs a Visibility");
  if (call_lesson) require(lesson.transfer_shadowed, "transfer_shadowed");
  const size_t nv = vertex_count(), nc = static_cast<size_t>(coeffs()), ns = samples_.count();
  std::vector<double> out(call_lesson ? nv * nc : 0, 0.0);
  hits_.clear();
  if (keep_hits) hits_.resize(nv);
  std::atomic<uint64_t> traced{0}, blocked{0};
  Progress progress(progress_, "transfer_shadowed", nv);

  parallel_for(nv, kVertexChunk, [&](size_t b, size_t e, int) {
    // 1. All rays of the batch, in one stream.
    std::vector<VisRay> rays;
    std::vector<uint32_t> index;
    std::vector<size_t> start(e - b + 1);
    rays.reserve((e - b) * ns / 2 + 16);
    for (size_t v = b; v < e; ++v) {
      start[v - b] = rays.size();
      vertex_rays(v, rays, index);
    }
    start[e - b] = rays.size();
    std::vector<uint8_t> ray_occluded(rays.size());
    std::vector<VisHit> ray_hits;
    if (keep_hits) {
      ray_hits.resize(rays.size());
      vis_->intersect_stream(rays.data(), rays.size(), ray_hits.data());
      for (size_t r = 0; r < rays.size(); ++r)
        ray_occluded[r] = ray_hits[r].triangle != UINT32_MAX;
    } else {
      vis_->occluded_stream(rays.data(), rays.size(), ray_occluded.data());
    }

    // 2. The lesson, vertex by vertex, on per-sample flags (zero below the horizon).
    std::vector<uint8_t> occluded(ns, 0);
    uint64_t n_blocked = 0;
    for (size_t v = b; v < e; ++v) {
      for (size_t r = start[v - b]; r < start[v - b + 1]; ++r) {
        occluded[index[r]] = ray_occluded[r];
        n_blocked += ray_occluded[r];
        if (keep_hits && ray_occluded[r])
          hits_[v].push_back({index[r], ray_hits[r].triangle, ray_hits[r].u, ray_hits[r].v});
      }
      if (call_lesson) {
        VertexVisibility vis{occluded.data(), nullptr};
        lesson.transfer_shadowed(vertex(v), samples_, vis, &out[v * nc]);
      }
      for (size_t r = start[v - b]; r < start[v - b + 1]; ++r) occluded[index[r]] = 0;
    }
    if (call_lesson) check_finite("transfer_shadowed", &out[b * nc], (e - b) * nc, coeffs(), b);
    traced += rays.size();
    blocked += n_blocked;
    progress.add(e - b);
  });
  rays_traced_ = traced;
  rays_occluded_ = blocked;
  return out;
}

std::vector<double> TransferSolver::bounce(const Lesson& lesson, const std::vector<double>& prev,
                                           const std::string& stage) const {
  PRT_ASSERT(has_hits(), "bounce() needs shadowed(…, keep_hits = true) first");
  require(lesson.transfer_bounce, "transfer_bounce");
  const size_t nv = vertex_count(), nc = static_cast<size_t>(coeffs()), ns = samples_.count();
  PRT_ASSERT(prev.size() == nv * nc, "previous bounce has V × coeffs entries");
  std::vector<double> out(nv * nc, 0.0);
  const TransferField field(mesh_.indices, prev, coeffs());
  Progress progress(progress_, stage, nv);

  parallel_for(nv, kVertexChunk, [&](size_t b, size_t e, int) {
    std::vector<uint8_t> occluded(ns, 0);
    std::vector<SampleHit> hits(ns);
    for (size_t v = b; v < e; ++v) {
      for (const HitRecord& h : hits_[v]) {
        occluded[h.sample] = 1;
        hits[h.sample] = SampleHit{h.triangle, h.u, h.v};
      }
      VertexVisibility vis{occluded.data(), hits.data()};
      lesson.transfer_bounce(vertex(v), samples_, vis, field, &out[v * nc]);
      for (const HitRecord& h : hits_[v]) {
        occluded[h.sample] = 0;
        hits[h.sample] = SampleHit{};
      }
    }
    check_finite(stage, &out[b * nc], (e - b) * nc, coeffs(), b);
    progress.add(e - b);
  });
  return out;
}

}  // namespace prt
