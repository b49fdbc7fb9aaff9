// prtlab bench transfer|project [--scene S] --json: throughput figures as one JSON object.
//
// transfer: the same rays, in the same process, traced twice —
//   raw_embree  the rays prebuilt in Embree's layout, batch by batch in the solver's trace order
//               (TransferSolver::batch_rays_embree), and only Visibility::occlude_embree
//               (rtcOccluded1M, INCOHERENT) over each batch, batches in parallel: the ceiling
//               for this mesh and sample set;
//   shadowed    TransferSolver::shadowed with the lesson: ray generation + tracing + the
//               lesson's per-vertex sums, i.e. what `precompute` spends.
//   ratio = shadowed rays/s ÷ raw rays/s (target ≥ 0.9), the median of 5 alternating rounds
//   (the machines are shared: one round is noisy). Both sides trace the same rays (built by
//   the solver's generator) in the same order, with the same flags and the same streams (one
//   per batch, cut into 1024-ray pieces), so the same packets. Then the
//   interreflection path: shadowed with hit records (rtcIntersect1M), and each bounce (a gather
//   over stored hits, no rays) relative to the shadowed pass (target ≤ 0.25). Every pass is timed
//   in wall seconds and in CPU seconds of the process (ratio_cpu, cpu_relative_to_shadowed: what
//   compares on a loaded machine), with the load average before and after.
// Default mesh (no --scene): an open box with a sphere inside, ~100k triangles.
// project: the lesson's project_light at several cubemap / lat-long sizes and orders.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/mman.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/bench_scale.h"
#include "cli/command.h"
#ifdef PRTLAB_WITH_RENDER
#include "cli/bench_render.h"
#endif
#include "core/parallel.h"
#include "mesh/procedural_mesh.h"
#include "precompute/memory_plan.h"
#include "precompute/precompute.h"
#include "sampling/sample_set.h"
#include "scene/scene.h"
#include "transfer/light.h"
#include "transfer/transfer_solver.h"
#include "visibility/visibility.h"

namespace prt::cli {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The rays of every vertex prebuilt in Embree's layout by the solver's own generator, batch by
/// batch in the solver's trace order (TransferSolver::batch_rays_embree: the rays shadowed()
/// traces, bit for bit and in the same order, tfar = +inf); start: each batch's first ray.
struct RawRays {
  std::vector<EmbreeRay> rays;
  std::vector<size_t> start;  ///< per batch, + the end
};
RawRays raw_rays(const TransferSolver& solver, size_t samples) {
  const size_t batch = TransferSolver::kBatchVertices, nv = solver.vertex_count();
  RawRays raw;
  std::vector<EmbreeRay> tmp(batch * samples);
  for (size_t b = 0; b < nv; b += batch) {
    raw.start.push_back(raw.rays.size());
    const size_t m = solver.batch_rays_embree(b, std::min(nv, b + batch), tmp.data());
    raw.rays.insert(raw.rays.end(), tmp.begin(), tmp.begin() + static_cast<std::ptrdiff_t>(m));
  }
  raw.start.push_back(raw.rays.size());
  return raw;
}

/// Raw Embree: each batch's prebuilt rays through Visibility::occlude_embree (rtcOccluded1M in
/// streams of Visibility::kStreamChunk, the solver's call and flags), batches in parallel as
/// the solver runs them. The rays are consumed (Embree marks occluded ones), so each timing gets
/// a fresh copy, made before the clock starts.
double raw_embree_seconds(const Visibility& vis, const RawRays& pristine, double* cpu) {
  std::vector<EmbreeRay> rays = pristine.rays;
  const std::vector<size_t>& start = pristine.start;
  auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  parallel_for(start.size() - 1, 1, [&](size_t b, size_t e, int) {
    for (size_t k = b; k < e; ++k) vis.occlude_embree(&rays[start[k]], start[k + 1] - start[k]);
  });
  *cpu = cpu_seconds() - c0;
  return since(t0);
}

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

nlohmann::json bench_transfer(const Lesson& L, const std::string& scene_path, int samples_n,
                              int order) {
  Mesh mesh;
  std::vector<double> albedo;
  std::string name;
  if (!scene_path.empty()) {
    PrecomputeInputs in = load_precompute_inputs(load_scene(scene_path), L);
    mesh = std::move(in.mesh);
    albedo = std::move(in.albedo);
    name = scene_path;
  } else {
    // 5 faces × 2·84² + 2·176·87 ≈ 101k triangles.
    mesh = make_open_box_with_object(2.0, 84, 0.5, 176, 88);
    albedo.assign(mesh.vertex_count(), 0.8);
    name = "procedural:open-box(84) + sphere(176x88)";
  }
  nlohmann::json j;
  j["bench"] = "transfer";
  j["scene"] = name;
  j["lesson"] = L.name;
  j["threads"] = num_threads();
  j["vertices"] = mesh.vertex_count();
  j["triangles"] = mesh.triangle_count();
  j["order"] = order;

  auto t0 = Clock::now();
  Visibility vis(mesh);
  j["bvh_seconds"] = since(t0);
  const SampleSet samples = make_sample_set(order, samples_n, 1);
  j["samples"] = samples.count();
  TransferSolver solver(mesh, albedo, samples, &vis);

  solver.shadowed(L, false);  // warm-up: page in the BVH, the allocator, the threads
  const RawRays pristine = raw_rays(solver, samples.count());
  const uint64_t raw_n = pristine.rays.size();
  // kRounds alternating pairs (raw first in even rounds, shadowed first in odd ones), so that a
  // burst of load from other processes hits both sides; every figure is the rounds' median.
  constexpr int kRounds = 5;
  // Each pass is also timed in CPU seconds of this process (cpu_seconds(), bench_scale.h): on
  // a loaded machine the wall times wait for a core, and the *_cpu ratios are what compare.
  j["load_average_before"] = load_average();
  std::vector<double> raw_t, sh_t, ratios, raw_c, sh_c, ratios_c;
  for (int r = 0; r < kRounds; ++r) {
    double raw_s = 0, sh_s = 0, raw_cpu = 0, sh_cpu = 0;
    for (int side = 0; side < 2; ++side) {
      if ((side == 0) == (r % 2 == 0)) {
        raw_s = raw_embree_seconds(vis, pristine, &raw_cpu);
      } else {
        t0 = Clock::now();
        const double c0 = cpu_seconds();
        solver.shadowed(L, false);
        sh_cpu = cpu_seconds() - c0;
        sh_s = since(t0);
      }
    }
    raw_t.push_back(raw_s);
    sh_t.push_back(sh_s);
    ratios.push_back(raw_s / sh_s);  // (rays/sh_s) / (rays/raw_s): the ray counts are equal
    raw_c.push_back(raw_cpu);
    sh_c.push_back(sh_cpu);
    ratios_c.push_back(raw_cpu / sh_cpu);
  }
  const double raw_s = median(raw_t), sh_s = median(sh_t), ratio = median(ratios);
  const double sh_cpu = median(sh_c), ratio_cpu = median(ratios_c);
  const uint64_t rays = solver.rays_traced();
  j["rays"] = rays;
  j["rays_equal"] = rays == raw_n;
  j["rounds"] = kRounds;
  j["raw_embree"] = {{"seconds", raw_s},
                     {"rays_per_s", raw_n / raw_s},
                     {"seconds_rounds", raw_t},
                     {"cpu_seconds", median(raw_c)},
                     {"cpu_seconds_rounds", raw_c}};
  j["shadowed"] = {{"seconds", sh_s},
                   {"rays_per_s", rays / sh_s},
                   {"seconds_rounds", sh_t},
                   {"cpu_seconds", sh_cpu},
                   {"cpu_seconds_rounds", sh_c}};
  j["ratio"] = ratio;
  j["ratio_rounds"] = ratios;
  j["ratio_cpu"] = ratio_cpu;
  j["ratio_cpu_rounds"] = ratios_c;
  j["ratio_target"] = 0.9;

  t0 = Clock::now();
  double c0 = cpu_seconds();
  std::vector<double> prev = solver.shadowed(L, true);
  const double hits_s = since(t0), hits_c = cpu_seconds() - c0;
  j["shadowed_with_hits"] = {{"seconds", hits_s},
                             {"rays_per_s", rays / hits_s},
                             {"cpu_seconds", hits_c},
                             {"occluded", solver.rays_occluded()}};
  nlohmann::json bounces = nlohmann::json::array();
  double worst = 0, worst_cpu = 0;
  for (int b = 1; b <= 2; ++b) {
    t0 = Clock::now();
    c0 = cpu_seconds();
    prev = solver.bounce(L, prev, "bounce_" + std::to_string(b));
    const double s = since(t0), c = cpu_seconds() - c0;
    worst = std::max(worst, s / sh_s);
    worst_cpu = std::max(worst_cpu, c / sh_cpu);
    bounces.push_back({{"bounce", b},
                       {"seconds", s},
                       {"relative_to_shadowed", s / sh_s},
                       {"cpu_seconds", c},
                       {"cpu_relative_to_shadowed", c / sh_cpu}});
  }
  j["bounces"] = bounces;
  j["bounce_relative_max"] = worst;
  j["bounce_cpu_relative_max"] = worst_cpu;
  j["bounce_target"] = 0.25;
  j["meets_targets"] = ratio >= 0.9 && worst <= 0.25;
  j["meets_targets_cpu"] = ratio_cpu >= 0.9 && worst_cpu <= 0.25;
  j["load_average_after"] = load_average();
  return j;
}

EnvMap bench_envmap(bool cubemap, int res) {
  // Smooth positive radiance with some structure; the values do not matter for timing.
  auto radiance = [](double a, double b) { return 1.0 + 0.5 * std::sin(7 * a) * std::cos(5 * b); };
  if (cubemap) {
    std::array<std::vector<float>, 6> faces;
    for (int f = 0; f < 6; ++f) {
      faces[f].resize(size_t(res) * res * 3);
      for (size_t i = 0; i < faces[f].size(); ++i)
        faces[f][i] =
            float(radiance(double(i % (3 * size_t(res))) / res, double(f) + i / (3.0 * res * res)));
    }
    return EnvMap::cubemap(res, std::move(faces), "procedural:bench");
  }
  std::vector<float> rgb(size_t(2 * res) * res * 3);
  for (size_t i = 0; i < rgb.size(); ++i)
    rgb[i] = float(radiance(double(i) / res, double(i) / rgb.size()));
  return EnvMap::latlong(2 * res, res, std::move(rgb), "procedural:bench");
}

nlohmann::json bench_project(const Lesson& lesson) {
  nlohmann::json j;
  j["bench"] = "project";
  j["lesson"] = lesson.name;
  nlohmann::json runs = nlohmann::json::array();
  struct Case {
    bool cube;
    int res;
  };
  for (Case c : {Case{true, 64}, Case{true, 256}, Case{false, 256}, Case{false, 512}}) {
    const EnvMap env = bench_envmap(c.cube, c.res);
    for (int order : {2, 4, 8}) {
      compute_light(lesson, env, order);  // warm-up
      int reps = 0;
      auto t0 = Clock::now();
      do {
        compute_light(lesson, env, order);
        ++reps;
      } while (since(t0) < 0.3);
      const double s = since(t0) / reps;
      runs.push_back({{"layout", c.cube ? "cubemap" : "latlong"},
                      {"size", c.cube ? std::to_string(c.res) + "x" + std::to_string(c.res) + "x6"
                                      : std::to_string(2 * c.res) + "x" + std::to_string(c.res)},
                      {"texels", env.texel_count()},
                      {"order", order},
                      {"ms", 1e3 * s},
                      {"mtexels_per_s", env.texel_count() / s / 1e6}});
    }
  }
  j["runs"] = runs;
  j["threads"] = 1;  // project_light is one serial loop in the lesson
  return j;
}

/// "10k,100k,1M" → {10000, 100000, 1000000}; UsageError naming the option otherwise.
std::vector<size_t> parse_sizes(const std::string& opt, const std::string& text) {
  std::vector<size_t> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (...) {
      used = 0;
    }
    std::string unit = used ? item.substr(used) : "";
    const double scale = unit == "" ? 1 : unit == "k" || unit == "K" ? 1e3 : unit == "M" ? 1e6 : 0;
    if (used == 0 || scale == 0 || !(x * scale >= 1) || x * scale > 1e8)
      throw UsageError{opt + ": '" + item + "' is not a size (expected e.g. 10k,100k,1M)"};
    out.push_back(static_cast<size_t>(std::llround(x * scale)));
  }
  if (out.empty()) throw UsageError{opt + " needs at least one size"};
  return out;
}

int run_bench(const Context& ctx, const std::vector<std::string>& argv) {
  Args args(argv,
            {"--scene", "--samples", "--order", "--sizes", "--orders", "--bounces", "--rounds",
             "--memory-budget", "--vertices", "--frames", "--lights"},
            {"--json", "--hybrid"});
  args.expect_positional(1, "one of: transfer, project, scale, render");
  const std::string what = args.positional()[0];
  nlohmann::json j;
  if (what == "transfer") {
    j = bench_transfer(ctx.lesson, args.get("--scene"),
                       static_cast<int>(args.get_int("--samples", 256, 1, 1 << 20)),
                       static_cast<int>(args.get_int("--order", 2, 0, 30)));
  } else if (what == "project") {
    j = bench_project(ctx.lesson);
  } else if (what == "scale") {
    ScaleOptions o;
    if (args.has("--sizes")) o.vertices = parse_sizes("--sizes", args.get("--sizes"));
    if (args.has("--orders")) {
      o.orders.clear();
      for (size_t n : parse_sizes("--orders", args.get("--orders")))
        o.orders.push_back(static_cast<int>(std::min<size_t>(n, 30)));
    }
    o.samples = static_cast<int>(args.get_int("--samples", 1024, 1, 1 << 20));
    o.bounces = static_cast<int>(args.get_int("--bounces", 2, 1, 16));
    o.rounds = static_cast<int>(args.get_int("--rounds", 3, 1, 99));
    if (args.has("--memory-budget") &&
        !parse_memory_size(args.get("--memory-budget"), &o.memory_budget))
      throw UsageError{"--memory-budget: '" + args.get("--memory-budget") +
                       "' is not a size (e.g. 4G)"};
    j = bench_scale(ctx.lesson, o);
#ifdef PRTLAB_WITH_RENDER
  } else if (what == "render" && args.has("--hybrid")) {
    j = bench_render_hybrid(ctx.lesson, args.get("--scene"),
                            static_cast<int>(args.get_int("--order", 2, 0, 10)), 1280, 720,
                            static_cast<int>(args.get_int("--frames", 10, 1, 1000)),
                            static_cast<int>(args.get_int("--lights", 4, 1, 4)));
  } else if (what == "render") {
    const size_t vertices =
        args.has("--vertices") ? parse_sizes("--vertices", args.get("--vertices")).at(0) : 100000;
    j = bench_render(ctx.lesson, args.get("--scene"),
                     static_cast<int>(args.get_int("--order", 2, 0, 10)), 1280, 720,
                     static_cast<int>(args.get_int("--frames", 10, 1, 1000)), vertices);
#endif
  } else {
    throw UsageError{"unknown benchmark '" + what +
                     "' (expected transfer, project, scale or render)"};
  }
  std::printf("%s\n", j.dump(args.has("--json") ? -1 : 2).c_str());
  return 0;
}

}  // namespace

Command command_bench() {
  return {
      "bench", "throughput benchmarks (transfer, project) as JSON",
      "prtlab bench transfer|project|scale|render [--scene S] [--samples N] [--order N] --json",
      "transfer  raw Embree rtcOccluded1M vs the full shadowed transfer on the same rays\n"
      "          (ratio, target >= 0.9), and each interreflection bounce relative to the\n"
      "          shadowed pass (target <= 0.25). Default mesh: open box + sphere, ~100k\n"
      "          triangles; --scene uses a scene's mesh. --samples (default 256), --order (2).\n"
      "project   the lesson's project_light at several cube-map / lat-long sizes and orders\n"
      "scale     cost against size: the transfer scene tessellated to --sizes (10k,100k,1M),\n"
      "          --orders (2,4), --samples (1024), --bounces (2): raw Embree vs shadowed, the\n"
      "          pass with hit records chunked under --memory-budget (4G), each bounce, peak\n"
      "          RSS, load average; --rounds (3) alternating rounds below 500k vertices\n"
      "render    PRT vs Lambert frame time on lavapipe (1280x720), a UV sphere of --vertices\n"
      "          (100k; 1M for the scale figures) or --scene's mesh; --order (2), --frames (10)\n"
      "render --hybrid  PRT alone vs the hybrid with k = 0..--lights (4) shadow maps, 1280x720,\n"
      "          on --scene (default bunny_city if `make models envmaps` ran, else a ball on a\n"
      "          floor); ratio_k1 = hybrid k=1 / PRT, target <= 1.5 (docs/hybrid.md)\n"
      "--json    one JSON object on one line (default: indented)",
      run_bench};
}

}  // namespace prt::cli
