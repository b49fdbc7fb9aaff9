// `prtlab bench scale`: the precompute's cost against the size of the mesh (docs/report.md,
// "Cost against size").
//
// Mesh: the `bench transfer` scene — an open box (five faces, divisions d) with a UV sphere
// (segments 2r, rings r) on its floor — tessellated so that each half has about half the target
// vertex count: the same surfaces at every size, so the fraction of blocked rays and the work a
// ray does stay the same and only the size changes.
//
// Per size, in one process, after the BVH build (bvh_seconds, bvh_rss_bytes: the growth of RSS):
// for each order,
//   1. raw Embree and the shadowed pass on the same rays, alternating (bench transfer's method:
//      rounds below 500k vertices, one round above; ratio = the median of raw_s / shadowed_s).
//      1M vertices × 1024 samples is ~5·10⁸ rays, 24 GB in Embree's layout: the raw side builds
//      them in pieces of whole batches, ~4M rays (untimed), in the solver's trace order
//      (TransferSolver::batch_rays_embree), and times only Visibility::occlude_embree on each
//      batch (the solver's call: the same streams, packets and flags);
//   2. the interreflection pipeline as precompute runs it: the shadowed pass with hit records,
//      chunked under memory_budget (precompute/memory_plan.h, the same planner), then each
//      bounce relative to the shadowed pass. Peak RSS (VmHWM, reset through
//      /proc/self/clear_refs just before) covers this part only: it is what precompute with
//      interreflection holds, less its light and output files.
//   retrace_seconds: what re-tracing the hits for one bounce would cost instead of spilling
//   (= the pass with hit records); spill_write/read_seconds: what spilling cost.
// load_average (1/5/15 min, /proc/loadavg) before and after each part: this is a shared machine,
// so every pass is also timed in CPU seconds of this process (getrusage, all threads): the
// *_cpu ratios are not inflated by waiting for a core, the wall-time ones are.
#include "cli/bench_scale.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <sys/resource.h>

#include "core/parallel.h"
#include "mesh/procedural_mesh.h"
#include "precompute/memory_plan.h"
#include "sampling/sample_set.h"
#include "transfer/transfer_solver.h"
#include "visibility/visibility.h"

namespace prt::cli {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// VmHWM / VmRSS of this process in bytes (0 if unreadable).
uint64_t status_bytes(const std::string& key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key + ":", 0) == 0) return std::stoull(line.substr(key.size() + 1)) * 1024;
  return 0;
}
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

/// The bench scene at about `target` vertices (see the file comment).
Mesh scale_mesh(size_t target, std::string* name) {
  const int d = std::max(2, static_cast<int>(std::lround(std::sqrt(target / 10.0))) - 1);
  const int r = std::max(3, static_cast<int>(std::lround(std::sqrt(target / 4.0))));
  *name = "procedural:open-box(" + std::to_string(d) + ") + sphere(" + std::to_string(2 * r) + "x" +
          std::to_string(r) + ")";
  return make_open_box_with_object(2.0, d, 0.5, 2 * r, r);
}

/// Raw Embree over the solver's rays in its trace order (batch_rays_embree), built in pieces of
/// whole batches outside the clock; each batch traced by Visibility::occlude_embree (the
/// solver's call: streams of kStreamChunk, the same flags), batches in parallel.
double raw_embree_seconds(const TransferSolver& solver, const Visibility& vis, size_t ns,
                          uint64_t* rays_out, double* cpu_out) {
  const size_t nv = solver.vertex_count(), batch = TransferSolver::kBatchVertices;
  const size_t piece_batches =
      std::max<size_t>(1, (size_t(4) << 20) / std::max<size_t>(ns * batch, 1));
  std::vector<EmbreeRay> rays(piece_batches * batch * ns);
  std::vector<size_t> start(piece_batches + 1);
  double seconds = 0, cpu = 0;
  uint64_t total = 0;
  for (size_t v0 = 0; v0 < nv; v0 += piece_batches * batch) {
    size_t m = 0, k = 0;
    for (size_t b = v0; b < std::min(nv, v0 + piece_batches * batch); b += batch, ++k) {
      start[k] = m;
      m += solver.batch_rays_embree(b, std::min(nv, b + batch), rays.data() + m);
    }
    start[k] = m;
    total += m;
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    parallel_for(k, 1, [&](size_t b, size_t e, int) {
      for (size_t i = b; i < e; ++i) vis.occlude_embree(&rays[start[i]], start[i + 1] - start[i]);
    });
    seconds += since(t0);
    cpu += cpu_seconds() - c0;
  }
  *rays_out = total;
  *cpu_out = cpu;
  return seconds;
}

nlohmann::json run_order(const Lesson& L, const Mesh& mesh, const std::vector<double>& albedo,
                         const Visibility& vis, int order, const ScaleOptions& o) {
  nlohmann::json j;
  j["order"] = order;
  const SampleSet samples = make_sample_set(order, static_cast<size_t>(o.samples), 1);
  const size_t ns = samples.count();
  j["samples"] = ns;
  TransferSolver solver(mesh, albedo, samples, &vis);
  const bool big = mesh.vertex_count() >= 500000;
  const int rounds = big ? 1 : std::max(1, o.rounds);

  // 1. raw Embree vs the shadowed pass (occlusion only), alternating.
  j["load_average_before"] = load_average();
  if (!big) solver.shadowed(L, false);  // warm-up (above 500k the first round is the warm-up)
  std::vector<double> raw_t, sh_t, ratios, raw_cpu, sh_cpu, cpu_ratios;
  uint64_t raw_rays = 0;
  for (int r = 0; r < rounds; ++r) {
    double raw_s = 0, sh_s = 0, raw_c = 0, sh_c = 0;
    for (int side = 0; side < 2; ++side) {
      const double c0 = cpu_seconds();
      if ((side == 0) == (r % 2 == 0)) {
        raw_s = raw_embree_seconds(solver, vis, ns, &raw_rays, &raw_c);
      } else {
        const auto t0 = Clock::now();
        solver.shadowed(L, false);
        sh_s = since(t0);
        sh_c = cpu_seconds() - c0;
      }
    }
    raw_t.push_back(raw_s);
    sh_t.push_back(sh_s);
    ratios.push_back(raw_s / sh_s);
    raw_cpu.push_back(raw_c);
    sh_cpu.push_back(sh_c);
    cpu_ratios.push_back(raw_c / sh_c);
  }
  const uint64_t rays = solver.rays_traced();
  const double sh_s = median(sh_t);
  j["rays"] = rays;
  j["rays_equal"] = rays == raw_rays;
  j["rounds"] = rounds;
  j["raw_embree_seconds"] = median(raw_t);
  j["shadowed_seconds"] = sh_s;
  j["raw_seconds_rounds"] = raw_t;
  j["shadowed_seconds_rounds"] = sh_t;
  j["ratio"] = median(ratios);
  j["ratio_rounds"] = ratios;
  const double sh_c = median(sh_cpu);
  j["shadowed_cpu_seconds"] = sh_c;
  j["raw_embree_cpu_seconds"] = median(raw_cpu);
  j["ratio_cpu"] = median(cpu_ratios);  // the same ratio in CPU time (see cpu_seconds)
  j["ray_order"] = "sample by sample within batches of " +
                   std::to_string(TransferSolver::kBatchVertices) + " vertices";
  j["shadowed_rays_per_s"] = rays / sh_s;
  j["shadowed_ns_per_ray"] = 1e9 * sh_s / static_cast<double>(rays);

  // 2. interreflection as precompute runs it: chunked hit records, then the bounces.
  MemoryInputs mi;
  mi.vertices = mesh.vertex_count();
  mi.triangles = mesh.triangle_count();
  mi.coeffs = samples.coeffs;
  mi.samples = ns;
  mi.threads = num_threads();
  mi.trace = mi.hits = true;
  mi.double_arrays = 3;
  const MemoryPlan plan = plan_memory(mi, o.memory_budget, o.scratch_dir, "bench scale");
  solver.set_memory({plan.chunk_vertices, o.scratch_dir});
  j["memory_plan"] = plan.line;
  reset_peak_rss();
  const uint64_t rss0 = status_bytes("VmRSS");
  auto t0 = Clock::now();
  double c0 = cpu_seconds();
  std::vector<double> prev = solver.shadowed(L, true);
  const double hits_s = since(t0), hits_c = cpu_seconds() - c0;
  std::vector<double> total = prev;
  nlohmann::json bounces = nlohmann::json::array();
  double worst = 0, worst_cpu = 0, bounce_sum = 0;
  for (int b = 1; b <= o.bounces; ++b) {
    t0 = Clock::now();
    c0 = cpu_seconds();
    prev = solver.bounce(L, prev, "bounce_" + std::to_string(b));
    const double s = since(t0), c = cpu_seconds() - c0;
    for (size_t i = 0; i < total.size(); ++i) total[i] += prev[i];
    worst = std::max(worst, s / sh_s);
    worst_cpu = std::max(worst_cpu, c / sh_c);
    bounce_sum += s;
    bounces.push_back({{"bounce", b},
                       {"seconds", s},
                       {"relative_to_shadowed", s / sh_s},
                       {"cpu_seconds", c},
                       {"cpu_relative_to_shadowed", c / sh_c}});
  }
  j["shadowed_with_hits_cpu_seconds"] = hits_c;
  j["bounce_cpu_relative_max"] = worst_cpu;
  const HitStore& h = solver.hits();
  j["shadowed_with_hits_seconds"] = hits_s;
  j["retrace_seconds"] = hits_s;
  j["occluded"] = solver.rays_occluded();
  j["hit_records"] = h.records();
  j["hit_bytes"] = h.bytes();
  j["hit_chunks"] = h.chunk_count();
  j["hit_max_chunk_bytes"] = h.max_chunk_bytes();
  j["spill_write_seconds"] = h.write_seconds();
  j["spill_read_seconds"] = h.read_seconds();
  j["bounces"] = bounces;
  j["bounce_relative_max"] = worst;
  j["interreflected_seconds"] = hits_s + bounce_sum;
  j["interreflected_ns_per_ray"] = 1e9 * (hits_s + bounce_sum) / static_cast<double>(rays);
  j["rss_before_bytes"] = rss0;
  j["peak_rss_bytes"] = status_bytes("VmHWM");
  j["load_average_after"] = load_average();
  return j;
}

}  // namespace

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

nlohmann::json load_average() {
  std::ifstream f("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  f >> a >> b >> c;
  return {a, b, c};
}

nlohmann::json bench_scale(const Lesson& L, const ScaleOptions& o) {
  nlohmann::json out;
  out["bench"] = "scale";
  out["lesson"] = L.name;
  out["threads"] = num_threads();
  out["samples"] = o.samples;
  out["bounces"] = o.bounces;
  out["memory_budget"] = o.memory_budget;
  out["load_average_start"] = load_average();
  nlohmann::json runs = nlohmann::json::array();
  for (size_t target : o.vertices) {
    std::string name;
    const Mesh mesh = scale_mesh(target, &name);
    const std::vector<double> albedo(mesh.vertex_count(), 0.8);
    const uint64_t rss0 = status_bytes("VmRSS");
    const auto t0 = Clock::now();
    const Visibility vis(mesh);
    const double bvh_s = since(t0);
    const uint64_t bvh_rss = status_bytes("VmRSS") - rss0;
    for (int order : o.orders) {
      nlohmann::json r = run_order(L, mesh, albedo, vis, order, o);
      r["target_vertices"] = target;
      r["mesh"] = name;
      r["vertices"] = mesh.vertex_count();
      r["triangles"] = mesh.triangle_count();
      r["bvh_seconds"] = bvh_s;
      r["bvh_rss_bytes"] = bvh_rss;
      runs.push_back(r);
    }
  }
  out["runs"] = runs;
  out["load_average_end"] = load_average();

  // The targets of issue 16, checked where the sizes were run.
  nlohmann::json checks = nlohmann::json::object();
  auto find = [&](size_t target, int order) -> const nlohmann::json* {
    for (const auto& r : runs)
      if (r["target_vertices"] == target && r["order"] == order) return &r;
    return nullptr;
  };
  for (int order : o.orders) {
    const std::string k = "order_" + std::to_string(order);
    const nlohmann::json* a = find(100000, order);
    const nlohmann::json* b = find(1000000, order);
    if (a && b) {
      checks[k]["shadowed_ns_per_ray_1M_over_100k"] =
          (*b)["shadowed_ns_per_ray"].get<double>() / (*a)["shadowed_ns_per_ray"].get<double>();
      checks[k]["interreflected_ns_per_ray_1M_over_100k"] =
          (*b)["interreflected_ns_per_ray"].get<double>() /
          (*a)["interreflected_ns_per_ray"].get<double>();
      // The same in CPU seconds per ray (the figures that compare on a loaded machine).
      auto per_ray = [](const nlohmann::json& r, const char* key) {
        return r[key].get<double>() / r["rays"].get<double>();
      };
      checks[k]["shadowed_cpu_per_ray_1M_over_100k"] =
          per_ray(*b, "shadowed_cpu_seconds") / per_ray(*a, "shadowed_cpu_seconds");
      checks[k]["raw_cpu_per_ray_1M_over_100k"] =
          per_ray(*b, "raw_embree_cpu_seconds") / per_ray(*a, "raw_embree_cpu_seconds");
    }
    if (b) checks[k]["peak_rss_bytes_1M"] = (*b)["peak_rss_bytes"];
  }
  out["checks"] = checks;
  out["targets"] = {{"peak_rss_bytes_1M", 4ull << 30},
                    {"ns_per_ray_1M_over_100k", 1.3},
                    {"ratio", 0.9},
                    {"bounce_relative_max", 0.25}};
  return out;
}

}  // namespace prt::cli
