// prtlab/apps/report/scene_sweeps.cpp — sections (b), (c), (d) and the stage list of the report.
#include "apps/report/scene_sweeps.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "analysis/error_metrics.h"
#include "analysis/pixel_reference.h"
#include "apps/common/vulkan_frame.h"
#include "envmap/envmap_convert.h"
#include "mesh/procedural_mesh.h"
#include "precompute/precompute.h"
#include "sampling/sample_set.h"
#include "scene/scene.h"
#include "sh/sh.h"
#include "transfer/brute_force.h"
#include "transfer/light.h"
#include "transfer/transfer_solver.h"
#include "visibility/visibility.h"

namespace prt {
namespace {

using nlohmann::json;

std::vector<double> add(std::vector<double> a, const std::vector<double>& b) {
  for (size_t i = 0; i < a.size(); ++i) a[i] += b[i];
  return a;
}

/// First sh_count(order) columns of a V × coeffs array.
std::vector<double> truncate_columns(const std::vector<double>& T, int coeffs, int order) {
  const size_t K = static_cast<size_t>(sh_count(order)), V = T.size() / coeffs;
  std::vector<double> out(V * K);
  for (size_t v = 0; v < V; ++v) std::copy_n(&T[v * coeffs], K, &out[v * K]);
  return out;
}

}  // namespace

json sweep_transfer(const Lesson& lesson, const SweepOptions& opt) {
  json out;
  // (b1) samples per vertex: a sphere on a plane, shadowed, order 2.
  {
    constexpr int kOrder = 2;
    const Mesh mesh = make_sphere_on_plane(1.0, 6.0, opt.quick ? 12 : 24, opt.quick ? 16 : 32,
                                           opt.quick ? 8 : 16);
    const std::vector<double> albedo(mesh.vertex_count(), 0.8);
    const Visibility vis(mesh);
    const size_t ref_n = opt.quick ? 4096 : 16384;
    const SampleSet ref_set = make_sample_set(kOrder, ref_n, 99);
    TransferSolver ref_solver(mesh, albedo, ref_set, &vis);
    Stopwatch swr;
    const auto ref = ref_solver.shadowed(lesson, false);
    json j = {{"mesh", mesh.source},
              {"vertices", mesh.vertex_count()},
              {"order", kOrder},
              {"reference_samples", ref_n},
              {"reference_seconds", swr.seconds()},
              {"metric",
               "relative RMS of shadowed transfer (all vertices, coefficients) vs the reference"},
              {"points", json::array()}};
    std::vector<double> xs, ys;
    for (size_t n = 16; n <= (opt.quick ? 1024u : 4096u); n *= 4) {
      const SampleSet set = make_sample_set(kOrder, n, 1);
      TransferSolver solver(mesh, albedo, set, &vis);
      Stopwatch sw;
      const auto T = solver.shadowed(lesson, false);
      const double t = sw.seconds();
      const double e = relative_rms_error(T, ref);
      j["points"].push_back(
          {{"samples", n}, {"error", e}, {"seconds", t}, {"rays", solver.rays_traced()}});
      xs.push_back(double(n)), ys.push_back(e);
    }
    const PowerLawFit f = fit_power_law(xs, ys);
    j["fit_vs_samples"] = {{"slope", f.slope}, {"intercept", f.intercept}};
    out["samples"] = j;
  }
  // (b2) bounces: an open box with a ball, albedo 0.8, interreflected = shadowed + Σ bounces.
  {
    constexpr int kOrder = 2;
    const Mesh mesh = make_open_box_with_object(2.0, opt.quick ? 6 : 10, 0.5, opt.quick ? 16 : 24,
                                                opt.quick ? 8 : 12);
    const double rho = 0.8;
    const std::vector<double> albedo(mesh.vertex_count(), rho);
    const Visibility vis(mesh);
    const SampleSet set = make_sample_set(kOrder, opt.quick ? 256 : 1024, 1);
    TransferSolver solver(mesh, albedo, set, &vis);
    Stopwatch sw0;
    const auto T0 = solver.shadowed(lesson, true);
    const double t0 = sw0.seconds();
    const int max_b = opt.quick ? 6 : 10;
    std::vector<std::vector<double>> sums{T0};
    std::vector<double> prev = T0, secs{t0}, incr{0};
    for (int b = 1; b <= max_b; ++b) {
      Stopwatch sw;
      auto Tb = solver.bounce(lesson, prev, "bounce_" + std::to_string(b));
      secs.push_back(sw.seconds());
      const std::vector<double> zero(Tb.size(), 0.0);
      incr.push_back(relative_rms_error(Tb, zero) / relative_rms_error(sums.back(), zero));
      sums.push_back(add(sums.back(), Tb));
      prev = std::move(Tb);
    }
    json j = {{"mesh", mesh.source},
              {"vertices", mesh.vertex_count()},
              {"albedo", rho},
              {"samples", set.count()},
              {"reference_bounces", max_b},
              {"metric",
               "relative RMS of interreflected transfer with b bounces vs max bounces; increment = "
               "|T^b| / |sum so far| (stop when below a tolerance)"},
              {"points", json::array()}};
    double cumulative = 0;
    for (int b = 0; b <= max_b; ++b) {
      cumulative += secs[b];
      j["points"].push_back({{"bounces", b},
                             {"error", relative_rms_error(sums[b], sums[max_b])},
                             {"increment", incr[b]},
                             {"seconds", cumulative}});
    }
    // The bounce count a tolerance of 1e-3 on the increment picks.
    int chosen = max_b;
    for (int b = 1; b <= max_b; ++b)
      if (incr[b] < 1e-3) {
        chosen = b;
        break;
      }
    j["convergence"] = {{"tolerance", 1e-3}, {"bounces", chosen}};
    out["bounces"] = j;
  }
  return out;
}

json sweep_image(const Lesson& lesson, const std::string& scene_path, const SweepOptions& opt,
                 double budget) {
  const Scene scene = load_scene(scene_path);
  const PrecomputeInputs in = load_precompute_inputs(scene, lesson);
  const int cube = opt.quick ? 8 : 16;
  const EnvMap env = resample_to_cubemap(in.env, cube, 8);
  const int W = opt.quick ? 48 : 96,
            H = std::max(1, W * scene.camera.height / std::max(1, scene.camera.width));
  const int max_order = opt.quick ? 4 : 8;
  const size_t samples = opt.quick ? 256 : 1024;
  const Visibility vis(in.mesh);
  const auto px = trace_camera(in.mesh, in.albedo, vis, scene.camera, W, H);
  size_t hits = 0;
  for (const auto& p : px) hits += p.hit;
  Stopwatch swb;
  const auto ref = brute_force_pixels(px, env, vis);
  const double t_brute_image = swb.seconds();
  const auto light = compute_light(lesson, env, max_order);
  json j = {{"scene", scene_path},
            {"vertices", in.mesh.vertex_count()},
            {"width", W},
            {"height", H},
            {"hit_pixels", hits},
            {"envmap", "resampled to a " + std::to_string(cube) + "^2 cubemap"},
            {"texels", env.texel_count()},
            {"samples", samples},
            {"mode", "shadowed"},
            {"brute_force_image_seconds", t_brute_image},
            {"metric",
             "relative RMS of RGB over the pixels covered by the mesh vs per-pixel brute force"},
            {"orders", json::array()}};
  std::vector<double> T_max;
  std::vector<double> errors(static_cast<size_t>(max_order + 1), 0.0);
  for (int N = 1; N <= max_order; ++N) {
    const SampleSet set = make_sample_set(N, samples, 1);
    TransferSolver solver(in.mesh, in.albedo, set, &vis);
    Stopwatch sw;
    const auto T = solver.shadowed(lesson, false);
    const double t_pre = sw.seconds();
    Stopwatch swf;
    const auto Lk =
        std::vector<double>(light.begin(), light.begin() + 3 * std::ptrdiff_t{sh_count(N)});
    const auto B = prt_radiance(T, sh_count(N), Lk);
    const double t_frame = swf.seconds();
    Stopwatch swp;
    const auto img = prt_pixels(px, in.mesh, T, sh_count(N), light, N);
    const double t_img = swp.seconds();
    errors[N] = image_error(px, img, ref);
    j["orders"].push_back({{"order", N},
                           {"coeffs", sh_count(N)},
                           {"error", errors[N]},
                           {"precompute_seconds", t_pre},
                           {"transfer_bytes", in.mesh.vertex_count() * sh_count(N) * sizeof(float)},
                           {"frame_seconds_cpu", t_frame},
                           {"prt_image_seconds", t_img}});
    if (N == max_order) T_max = T;
    (void)B;
  }
  // (c) the headless Vulkan frame at each order: same mesh, cubemap, camera and W×H as the CPU
  // image (vulkan_frame.h); frame_ms null with a reason when there is no device or renderer.
  json vk;
  {
    VulkanFrameInputs vi;
    vi.mesh = &in.mesh;
    vi.env = &env;
    vi.camera = scene.camera;
    vi.width = W;
    vi.height = H;
    vi.transfer = T_max;
    vi.coeffs = sh_count(max_order);
    vi.light = light;
    vi.max_order = max_order;
    vi.reps = opt.quick ? 3 : 7;
    vi.lesson = &lesson;
    vk = vulkan_frame_times(vi);
    for (auto& o : j["orders"]) {
      const std::string key = std::to_string(o["order"].get<int>());
      o["frame_ms"] = vk["frame_ms"].is_object() ? vk["frame_ms"][key] : json(nullptr);
    }
    j["vulkan"] = vk;
  }
  // (d) brute force per frame vs PRT per frame, per vertex: the vertex radiance every frame
  // needs. Brute force on a subset of vertices (evenly spaced), scaled to the whole mesh.
  {
    const size_t V = in.mesh.vertex_count(), subset = std::min<size_t>(V, opt.quick ? 300 : 2000);
    std::vector<size_t> verts(subset);
    for (size_t i = 0; i < subset; ++i) verts[i] = i * V / subset;
    Stopwatch swb2;
    (void)brute_force_radiance(in.mesh, in.albedo, env, &vis, verts);
    const double per_vertex_brute = swb2.seconds() / subset;
    const auto T2 = truncate_columns(T_max, sh_count(max_order), 2);
    const std::vector<double> L2(light.begin(), light.begin() + 27);
    const int reps = 20;
    Stopwatch swp2;
    for (int r = 0; r < reps; ++r) (void)prt_radiance(T2, 9, L2);
    const double prt_frame = swp2.seconds() / reps;
    const double brute_frame = per_vertex_brute * V;
    j["brute_vs_prt"] = {
        {"vertices", V},
        {"brute_force_vertices_timed", subset},
        {"texels", env.texel_count()},
        {"brute_force_frame_seconds", brute_frame},
        {"prt_frame_seconds_order2", prt_frame},
        {"ratio", brute_frame / prt_frame},
        {"image_ratio",
         t_brute_image / std::max(1e-9, j["orders"][1]["prt_image_seconds"].get<double>())},
        {"note",
         "per-vertex radiance of one frame on the CPU; brute force extrapolated from the "
         "timed subset; PRT = 9 dot products x 3 channels per vertex"}};
    // The same brute-force frame over the measured Vulkan PRT frame at order 2 (the whole frame:
    // sky pass, vertex shading, raster; no readback).
    json& d = j["brute_vs_prt"];
    if (vk["frame_ms"].is_object() && vk["frame_ms"].contains("2")) {
      const double s_vk = vk["frame_ms"]["2"].get<double>() / 1000.0;
      d["vulkan_prt_frame_seconds_order2"] = s_vk;
      d["ratio_vulkan"] = brute_frame / std::max(1e-9, s_vk);
    } else {
      d["vulkan_prt_frame_seconds_order2"] = nullptr;
      d["ratio_vulkan"] = nullptr;
      d["vulkan_reason"] = vk.value("reason", std::string("no order-2 Vulkan frame"));
    }
  }
  // --error-budget: the smallest order meeting the target, then the smallest sample count.
  if (budget > 0) {
    int order = -1;
    for (int N = 1; N <= max_order; ++N)
      if (errors[N] <= budget) {
        order = N;
        break;
      }
    json b = {{"target", budget}};
    if (order < 0) {
      b["met"] = false;
      b["note"] = "no order up to " + std::to_string(max_order) + " meets the target at " +
                  std::to_string(samples) + " samples";
    } else {
      size_t chosen = samples;
      double err = errors[order];
      for (size_t n : {16u, 64u, 256u, 1024u}) {
        if (n >= samples) break;
        const SampleSet set = make_sample_set(order, n, 1);
        TransferSolver solver(in.mesh, in.albedo, set, &vis);
        const auto T = solver.shadowed(lesson, false);
        const double e =
            image_error(px, prt_pixels(px, in.mesh, T, sh_count(order), light, order), ref);
        if (e <= budget) {
          chosen = n, err = e;
          break;
        }
      }
      b["met"] = true;
      b["order"] = order;
      b["samples"] = chosen;
      b["error"] = err;
    }
    j["error_budget"] = b;
  }
  return j;
}

json scene_stages(const Lesson& lesson, const std::vector<std::string>& scene_paths,
                  const SweepOptions& opt) {
  json out = json::array();
  for (const auto& p : scene_paths) {
    json s = {{"scene", std::filesystem::path(p).filename().string()}};
    try {
      const Scene scene = load_scene(p);
      const PrecomputeInputs in = load_precompute_inputs(scene, lesson);
      PrecomputeOptions po;
      po.use_cache = false;
      po.samples = std::min(scene.prt.samples, opt.quick ? 16 : 256);
      Stopwatch sw;
      const PrecomputeResult r = run_precompute(in, po);
      s["seconds"] = sw.seconds();
      s["vertices"] = r.vertices;
      s["samples_used"] = r.prt.samples;
      s["modes"] = json::array();
      for (auto m : r.prt.modes) s["modes"].push_back(to_string(m));
      s["built_visibility"] = r.built_visibility;
      s["stages"] = json::array();
      for (const auto& st : r.stages)
        s["stages"].push_back({{"name", st.name},
                               {"status", to_string(st.status)},
                               {"reason", st.reason},
                               {"seconds", st.seconds}});
    } catch (const std::exception& e) {
      s["error"] = e.what();
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace prt
