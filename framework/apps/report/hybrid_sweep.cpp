// prtlab/apps/report/hybrid_sweep.cpp — the report's hybrid section (hybrid_sweep.h).
#include "apps/report/hybrid_sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numbers>

#include <glm/geometric.hpp>

#include "analysis/error_metrics.h"
#include "analysis/hybrid_reference.h"
#include "analysis/pixel_reference.h"
#include "apps/common/hybrid_truth.h"
#include "apps/common/vulkan_frame.h"
#include "core/error.h"
#include "core/parallel.h"
#include "envmap/envmap_convert.h"
#include "lights/light_extraction.h"
#include "precompute/precompute.h"
#include "sampling/sample_set.h"
#include "scene/scene.h"
#include "sh/sh.h"
#include "transfer/light.h"
#include "transfer/transfer_solver.h"

namespace prt {
namespace {

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

nlohmann::json hybrid_frame_times(const Lesson& lesson, const Mesh& mesh, const EnvMap& env,
                                  const std::vector<double>& albedo, const Camera& camera,
                                  const std::vector<double>& transfer, int coeffs,
                                  const std::vector<double>& light, int rounds) {
  using nlohmann::json;
  double load[3] = {0, 0, 0};
  const bool have_load = getloadavg(load, 3) == 3;
  LightExtractionOptions all;
  all.count = kMaxLights;
  const LightExtraction x = extract_lights(lesson, env, all);
  VulkanPrtView view(mesh, env, lesson);
  view.set_prt(transfer, coeffs, light);
  // Timing only: the k lights of one extraction and its residual (the cost of a light does not
  // depend on its power, nor PRT's on the light's values).
  view.set_lights(x.lights, compute_light(lesson, x.residual, sh_order_of(coeffs)), albedo);
  const int n = static_cast<int>(x.lights.size()), W = 1280, H = 720;
  std::vector<std::vector<double>> ms(static_cast<size_t>(n) + 2);  // 0 PRT, 1 + k hybrid k
  std::vector<double> ratios;
  for (int r = 0; r < rounds && view.available(); ++r) {
    std::vector<double> t(ms.size(), 0.0);
    for (size_t i = 0; i < ms.size(); ++i) {  // every variant each round, order rotated
      const size_t v = (i + static_cast<size_t>(r)) % ms.size();
      const auto f =
          v == 0 ? view.frame_ms(camera, W, H, 2, 1)
                 : view.frame_ms(camera, W, H, 2, 1, HybridMode::Hybrid, static_cast<int>(v) - 1);
      if (!f) break;
      t[v] = *f;
      ms[v].push_back(*f);
    }
    if (n >= 1 && t[0] > 0) ratios.push_back(t[2] / t[0]);
  }
  if (!view.available()) return {{"available", false}, {"reason", view.reason()}};
  json hk = json::array();
  for (size_t v = 1; v < ms.size(); ++v) hk.push_back(median_of(ms[v]));
  json j = {{"available", true},
            {"device", view.device_name()},
            {"width", W},
            {"height", H},
            {"order", 2},
            {"rounds", rounds},
            {"lights_found", n},
            {"prt_ms", median_of(ms[0])},
            {"hybrid_ms", hk},
            {"ratio_k1", ratios.empty() ? json(nullptr) : json(median_of(ratios))},
            {"note",
             "shadow maps drawn once (nothing moves); each frame submitted and waited for, no "
             "readback; median of rounds that time every variant in a rotated order"}};
  if (have_load) j["load_average"] = {load[0], load[1], load[2]};
  return j;
}

nlohmann::json sweep_hybrid(const Lesson& lesson, const std::string& scene_path,
                            const SweepOptions& opt) {
  using nlohmann::json;
  Scene scene;
  try {
    scene = load_scene(scene_path);
  } catch (const InputError& e) {
    return {{"skipped", std::string(e.what())}};
  }
  const PrecomputeInputs in = load_precompute_inputs(scene, lesson);
  const int W = opt.quick ? 96 : 192, H = W * scene.camera.height / scene.camera.width;
  const int samples = opt.quick ? 256 : 1024, top = 8;
  Visibility vis(in.mesh);
  const std::vector<PixelSurface> px = trace_camera(in.mesh, in.albedo, vis, scene.camera, W, H);

  json j;
  j["scene"] = scene_path;
  j["pixels"] = {W, H};
  j["orders"] = {2, 4, 8};
  j["samples"] = samples;
  // ---- truth -------------------------------------------------------------------------------
  Stopwatch st;
  LightExtractionOptions all;
  all.count = kMaxLights;
  const std::vector<glm::dvec3> truth = hybrid_truth_pixels(lesson, px, in.env, vis);
  j["truth_seconds"] = st.seconds();
  // ---- precompute: the transfer once at order 8, the lights for each k ------------------------
  Stopwatch stt;
  const SampleSet set = make_sample_set(top, samples, 1);
  TransferSolver solver(in.mesh, in.albedo, set, &vis);
  const std::vector<double> T = solver.shadowed(lesson, false);
  const double transfer_s = stt.seconds();
  const int C = sh_count(top);
  Stopwatch sl;
  const std::vector<double> full = compute_light(lesson, in.env, top);
  const double light_s = sl.seconds();
  j["precompute_seconds"] = {{"transfer_shadowed_order8", transfer_s}, {"light_order8", light_s}};
  json points = json::array();
  std::map<std::string, double> err;  // "prt/2", "hybrid1/2", ...
  for (int N : {2, 4, 8}) {
    Stopwatch s;
    const double e = image_error(px, prt_pixels(px, in.mesh, T, C, full, N), truth);
    points.push_back(
        {{"mode", "prt"}, {"k", 0}, {"order", N}, {"error", e}, {"seconds", s.seconds()}});
    err["prt/" + std::to_string(N)] = e;
  }
  json per_k = json::array();
  for (int k = 0; k <= kMaxLights; ++k) {
    LightExtractionOptions o;
    o.count = k;
    Stopwatch se;
    const LightExtraction x = extract_lights(lesson, in.env, o);
    const double extract_s = se.seconds();
    Stopwatch sr;
    const std::vector<double> R = compute_light(lesson, x.residual, top);
    const double residual_s = sr.seconds();
    per_k.push_back({{"k", k},
                     {"found", x.lights.size()},
                     {"extract_seconds", extract_s},
                     {"residual_projection_seconds", residual_s},
                     {"note", x.note}});
    const std::vector<glm::dvec3> lp =
        light_pixels(px, in.mesh, in.albedo, x.lights, light_visibility(px, x.lights, &vis, 16));
    for (int N : {2, 4, 8}) {
      Stopwatch s;
      std::vector<glm::dvec3> b = prt_pixels(px, in.mesh, T, C, R, N);
      for (size_t i = 0; i < b.size(); ++i) b[i] += lp[i];
      const double e = image_error(px, b, truth);
      points.push_back(
          {{"mode", "hybrid"}, {"k", k}, {"order", N}, {"error", e}, {"seconds", s.seconds()}});
      err["hybrid" + std::to_string(k) + "/" + std::to_string(N)] = e;
    }
  }
  j["points"] = points;
  j["lights"] = per_k;
  // ---- frame time on the renderer (lavapipe here): PRT alone vs the hybrid, k = 0…4 ----------
  const json ft = hybrid_frame_times(lesson, in.mesh, in.env, in.albedo, scene.camera, T, C, full,
                                     opt.quick ? 3 : 7);
  j["frame_time"] = ft;
  json frame_target = {{"met", nullptr}, {"note", ft.value("reason", std::string())}};
  if (ft.value("available", false) && ft["ratio_k1"].is_number()) {
    const double r = ft["ratio_k1"].get<double>();
    char note[200];
    std::snprintf(note, sizeof note, "%.0f ms vs %.0f ms: %.2fx (%s, load %.1f)",
                  ft["hybrid_ms"][1].get<double>(), ft["prt_ms"].get<double>(), r,
                  ft["device"].get<std::string>().c_str(),
                  ft.contains("load_average") ? ft["load_average"][0].get<double>() : -1.0);
    frame_target = {{"ratio", r}, {"want", "<= 1.5"}, {"met", r <= 1.5}, {"note", note}};
  }
  const double h2 = err["hybrid1/2"], p2 = err["prt/2"], p8 = err["prt/8"];
  j["targets"] = {{"hybrid_k1_order2_vs_prt_order2",
                   {{"ratio", p2 / h2}, {"want", ">= 2.5"}, {"met", p2 / h2 >= 2.5}}},
                  {"hybrid_k1_order2_vs_prt_order8",
                   {{"hybrid", h2}, {"prt8", p8}, {"want", "hybrid < prt8"}, {"met", h2 < p8}}},
                  {"frame_time_k1_vs_prt_1280x720", frame_target}};
  return j;
}

}  // namespace prt
