// `prtlab bench render`: what PRT shading costs over the cheapest diffuse shading.
//
// Both variants are entry points of the one mesh pass (render/shaders/prt_mesh_prt.vert vs
// prt_mesh_lambert.vert), one pipeline layout, the same mesh, resolution, sky pass, no readback;
// they differ only in the vertex work (render/mesh_pass.h says what each variant reads):
//   PRT      position + K transfer coefficients (vertex attributes, K padded to vec4s), K
//            light vec4 from the uniform buffer, 3K multiply-adds;
//   Lambert  position + normal, one normalize and one dot product.
// Timing on a shared machine: after one warm-up frame of each variant, 3·frames rounds of one
// PRT frame and one Lambert frame, the order swapped every round (HeadlessRenderer::
// time_frames: submitted and waited for one at a time). Each round's two frames lie ~0.1 s
// apart, so a background build slows both alike; ratio is the median of the per-round ratios,
// prt_ms and lambert_ms the medians of the frame times (best_* the fastest frames, for
// comparison with the old best-of-3-rounds figure).
#include "cli/bench_render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <vector>

#include <glm/geometric.hpp>

#include "cli/render_args.h"
#include "core/error.h"
#include "envmap/procedural_envmap.h"
#include "lights/light_extraction.h"
#include "mesh/procedural_mesh.h"
#include "render/renderer.h"
#include "render/shadow_pass.h"
#include "scene/scene.h"
#include "sh/sh.h"

namespace prt::cli {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Synthetic transfer [V, K] that looks like one: 0.25 · Y_k(n).
PrtArrays synthetic_prt(const Mesh& mesh, int order) {
  const int K = sh_count(order);
  PrtArrays prt;
  prt.coeffs = K;
  prt.vertices = mesh.vertex_count();
  prt.transfer.resize(prt.vertices * static_cast<size_t>(K));
  prt.light.assign(static_cast<size_t>(K) * 3, 0.0);
  prt.light[0] = prt.light[1] = prt.light[2] = 1.0;
  prt.transfer_file = "bench render (synthetic transfer)";
  prt.light_file = "bench light";
  std::vector<double> y(static_cast<size_t>(K));
  for (size_t v = 0; v < prt.vertices; ++v) {
    eval_sh(order, glm::dvec3(mesh.normals[v]), y.data());
    for (int k = 0; k < K; ++k) prt.transfer[v * K + k] = static_cast<float>(0.25 * y[k]);
  }
  return prt;
}

nlohmann::json load_averages() {
  double l[3] = {0, 0, 0};
  if (getloadavg(l, 3) != 3) return nullptr;
  return {l[0], l[1], l[2]};
}

}  // namespace

nlohmann::json bench_render(const Lesson& lesson, const std::string& scene_path, int order,
                            int width, int height, int frames, size_t vertices) {
  Mesh mesh;
  Camera cam;
  std::string mesh_name = scene_path;
  if (scene_path.empty()) {
    // 2 + segments·(rings − 1) vertices, segments ≈ 1.6·rings: 400 × 251 → 100,002 vertices
    // (200k triangles); 1265 × 791 → 999,352.
    int rings = std::max(3, static_cast<int>(std::lround(std::sqrt(vertices / 1.6))));
    int segments = std::max(3, static_cast<int>(std::lround(1.6 * rings)));
    if (vertices == 100000) segments = 400, rings = 251;  // the mesh of the earlier figures
    mesh = make_sphere(1.0, segments, rings);
    mesh_name = "procedural:sphere(" + std::to_string(segments) + "x" + std::to_string(rings) + ")";
    cam.eye = {0, 0.5, 3.2};
  } else {
    Scene scene = load_scene(scene_path);
    mesh = build_scene_mesh(scene);
    cam = scene.camera;
  }
  const PrtArrays prt = synthetic_prt(mesh, order);

  HeadlessRenderer r(renderer_options(lesson, false));
  r.set_envmap(make_procedural_envmap("sky", 32, {}));
  r.set_mesh(mesh);
  r.set_prt(prt);
  FrameSettings f;
  f.camera = cam;
  f.width = width;
  f.height = height;
  const int rounds = 3 * std::max(frames, 1);
  std::vector<double> prt_ms, lambert_ms, ratios;
  auto time_one = [&](Shading s, bool warm_up) {
    f.shading = s;
    return r.time_frames(f, 1, warm_up);
  };
  time_one(Shading::Prt, true);
  time_one(Shading::Lambert, true);
  for (int round = 0; round < rounds; ++round) {
    double p, l;
    if (round % 2 == 0) {
      p = time_one(Shading::Prt, false);
      l = time_one(Shading::Lambert, false);
    } else {
      l = time_one(Shading::Lambert, false);
      p = time_one(Shading::Prt, false);
    }
    prt_ms.push_back(p);
    lambert_ms.push_back(l);
    ratios.push_back(p / l);
  }
  const double best_prt = *std::min_element(prt_ms.begin(), prt_ms.end());
  const double best_lambert = *std::min_element(lambert_ms.begin(), lambert_ms.end());
  nlohmann::json j;
  j["bench"] = "render";
  j["device"] = r.device_name();
  j["mesh"] = mesh_name;
  j["vertices"] = mesh.vertex_count();
  j["triangles"] = mesh.triangle_count();
  j["width"] = width;
  j["height"] = height;
  j["order"] = order;
  j["coeffs"] = prt.coeffs;
  j["frames_per_round"] = 1;  // per variant
  j["rounds"] = rounds;
  j["prt_ms"] = median(prt_ms);
  j["lambert_ms"] = median(lambert_ms);
  j["ratio"] = median(ratios);
  j["best_prt_ms"] = best_prt;
  j["best_lambert_ms"] = best_lambert;
  j["best_ratio"] = best_prt / best_lambert;
  j["prt_fps"] = 1000.0 / j["prt_ms"].get<double>();
  j["transfer_bytes"] = prt.transfer.size() * sizeof(float);
  j["target_ratio"] = 1.1;
  return j;
}

}  // namespace prt::cli

namespace prt::cli {

nlohmann::json bench_render_hybrid(const Lesson& lesson, const std::string& scene_path, int order,
                                   int width, int height, int frames, int max_lights) {
  const nlohmann::json load_start = load_averages();
  Mesh mesh;
  Camera cam;
  EnvMap env = make_procedural_envmap("sky", 32, {});
  std::vector<double> albedo;
  std::string scene_name;
  std::vector<ExtractedLight> lights;
  const std::string path = scene_path.empty() ? "assignments/scenes/bunny_city.json" : scene_path;
  try {
    const Scene scene = load_scene(path);
    mesh = build_scene_mesh(scene);
    env = build_scene_envmap(scene);
    albedo = vertex_albedo(scene, mesh);
    cam = scene.camera;
    LightExtractionOptions o;
    o.count = max_lights;
    lights = extract_lights(lesson, env, o).lights;
    scene_name = path;
  } catch (const InputError& e) {
    if (!scene_path.empty()) throw;
    // No `make models` / `make envmaps`: a ball on a floor, as the hybrid tests use.
    mesh = make_sphere_on_plane(1.0, 6.0, 128, 64, 32);
    albedo.assign(mesh.vertex_count(), 0.7);
    cam.eye = {0, 3.2, 6};
    cam.target = {0, 0.5, 0};
    cam.fov_deg = 40;
    scene_name = "synthetic: ball on a floor (" + std::string(e.what()) + ")";
  }
  // Pad with synthetic 0.5° suns (the cost of a light does not depend on its power).
  const glm::dvec3 dirs[4] = {
      {0.45, 0.75, 0.5}, {-0.6, 0.6, 0.3}, {0.2, 0.8, -0.6}, {-0.3, 0.5, -0.7}};
  for (int j = static_cast<int>(lights.size()); j < max_lights; ++j) {
    ExtractedLight l;
    l.direction = glm::normalize(dirs[j]);
    l.power = glm::dvec3(1.0);
    l.angular_radius = 0.5 * std::acos(-1.0) / 180.0;
    l.solid_angle = 2.0 * std::acos(-1.0) * (1.0 - std::cos(l.angular_radius));
    lights.push_back(l);
  }
  lights.resize(static_cast<size_t>(max_lights));
  const PrtArrays prt = synthetic_prt(mesh, order);

  HeadlessRenderer r(renderer_options(lesson, false));
  r.set_envmap(env);
  r.set_mesh(mesh);
  r.set_prt(prt);
  r.set_lights(lights, prt.light, albedo, "bench lights");
  FrameSettings f;
  f.camera = cam;
  f.width = width;
  f.height = height;
  // Variants: 0 = PRT alone, 1 + k = the hybrid with k lights (maps kept: nothing moves),
  // 2 + max_lights = the hybrid with 1 light and its map redrawn every frame, 3 + max_lights =
  // the hybrid with 1 light and every triangle drawn with the taps (the split's control,
  // render/shadow_pass.h "Triangles without taps").
  const int nv = max_lights + 4, k1 = std::min(1, max_lights);
  const int redrawn = nv - 2, all_taps = nv - 1;
  auto time_one = [&](int v, bool warm_up) {
    f.shading = v == 0 ? Shading::Prt : Shading::Hybrid;
    f.lights = v >= redrawn ? k1 : v - 1;
    f.redraw_shadow_maps = v == redrawn;
    f.taps_everywhere = v == all_taps;
    return r.time_frames(f, 1, warm_up);
  };
  const int rounds = 3 * std::max(frames, 1);
  std::vector<std::vector<double>> ms(static_cast<size_t>(nv));
  std::vector<double> ratios, dynamic_ratios, all_taps_ratios;
  // The static variants in rounds of their own, then the redrawn one against PRT alone: a map
  // redrawn drops every k's split (the next frame that keeps the maps splits them again).
  for (int v = 0; v < nv; ++v)
    if (v != redrawn) time_one(v, true), time_one(v, false);
  for (int round = 0; round < rounds; ++round) {  // each round all variants, order rotated
    std::vector<double> t(static_cast<size_t>(nv));
    for (int i = 0; i < nv; ++i) {
      const int v = (i + round) % nv;
      if (v == redrawn) continue;
      t[v] = time_one(v, false);
      ms[v].push_back(t[v]);
    }
    ratios.push_back(t[1 + k1] / t[0]);
    all_taps_ratios.push_back(t[all_taps] / t[0]);
  }
  f.shading = Shading::Hybrid;  // the split of k = 1, for the record
  f.lights = k1;
  f.redraw_shadow_maps = f.taps_everywhere = false;
  r.time_frames(f, 1, false);
  const std::array<size_t, 2> split = r.hybrid_split();
  time_one(redrawn, true);
  for (int round = 0; round < rounds; ++round) {  // PRT and the redrawn map, alternating
    double t[2];
    for (int i = 0; i < 2; ++i) {
      const bool prt = (i + round) % 2 == 0;
      t[prt ? 0 : 1] = time_one(prt ? 0 : redrawn, false);
    }
    ms[redrawn].push_back(t[1]);
    dynamic_ratios.push_back(t[1] / t[0]);
  }
  nlohmann::json j;
  j["bench"] = "render --hybrid";
  j["device"] = r.device_name();
  j["scene"] = scene_name;
  j["vertices"] = mesh.vertex_count();
  j["triangles"] = mesh.triangle_count();
  j["width"] = width;
  j["height"] = height;
  j["order"] = order;
  j["shadow_map"] = {vk::kShadowMapSize, vk::kShadowMapSize};
  j["rounds"] = rounds;
  j["prt_ms"] = median(ms[0]);
  nlohmann::json per_k = nlohmann::json::array();
  for (int k = 0; k <= max_lights; ++k) per_k.push_back(median(ms[1 + k]));
  j["hybrid_ms"] = per_k;  // index k; shadow maps drawn once (nothing moves)
  j["hybrid_k1_redrawn_ms"] = median(ms[redrawn]);    // the map drawn every frame
  j["hybrid_k1_all_taps_ms"] = median(ms[all_taps]);  // no split: every triangle with taps
  j["k1_triangles_with_taps"] = split[0];
  j["k1_triangles_without_taps"] = split[1];
  j["ratio_k1"] = median(ratios);
  j["ratio_k1_redrawn"] = median(dynamic_ratios);
  j["ratio_k1_all_taps"] = median(all_taps_ratios);
  j["target_ratio_k1"] = 1.5;
  j["met"] = median(ratios) <= 1.5;
  j["load_average_start"] = load_start;
  j["load_average_end"] = load_averages();
  return j;
}

}  // namespace prt::cli
