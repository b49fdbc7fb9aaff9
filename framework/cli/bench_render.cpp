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
#include <cmath>
#include <vector>

#include "cli/render_args.h"
#include "envmap/procedural_envmap.h"
#include "mesh/procedural_mesh.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "sh/sh.h"

namespace prt::cli {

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
  for (size_t v = 0; v < prt.vertices; ++v) {  // any finite values do; these look like transfer
    eval_sh(order, glm::dvec3(mesh.normals[v]), y.data());
    for (int k = 0; k < K; ++k) prt.transfer[v * K + k] = static_cast<float>(0.25 * y[k]);
  }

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
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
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
  j["coeffs"] = K;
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
