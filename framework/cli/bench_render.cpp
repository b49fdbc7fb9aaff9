// `prtlab bench render`: what PRT shading costs over the cheapest diffuse shading.
//
// Both variants come from one shader source (render/shaders/prt_mesh.vert: SHADING_PRT vs
// SHADING_LAMBERT) and one pipeline layout; they differ only in the vertex work: K storage-
// buffer reads of T plus K of L and 3K multiply-adds for PRT, one dot product for Lambert.
// Frames are submitted and waited for one at a time, without readback (HeadlessRenderer::
// time_frames); each variant is timed in 3 alternating rounds and the best round is kept, so
// a background process on the shared machine inflates neither number on its own.
#include "cli/bench_render.h"

#include <algorithm>
#include <cmath>

#include "cli/render_args.h"
#include "envmap/procedural_envmap.h"
#include "mesh/procedural_mesh.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "sh/sh.h"

namespace prt::cli {

nlohmann::json bench_render(const std::string& scene_path, int order, int width, int height,
                            int frames) {
  Mesh mesh;
  Camera cam;
  if (scene_path.empty()) {
    mesh = make_sphere(1.0, 400, 251);  // 2 + 400·250 = 100,002 vertices, 200k triangles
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
  prt.transfer_file = "bench transfer";
  prt.light_file = "bench light";
  std::vector<double> y(static_cast<size_t>(K));
  for (size_t v = 0; v < prt.vertices; ++v) {  // any finite values do; these look like transfer
    eval_sh(order, glm::dvec3(mesh.normals[v]), y.data());
    for (int k = 0; k < K; ++k) prt.transfer[v * K + k] = static_cast<float>(0.25 * y[k]);
  }

  HeadlessRenderer r(renderer_options(false));
  r.set_envmap(make_procedural_envmap("sky", 32, {}));
  r.set_mesh(mesh);
  r.set_prt(prt);
  FrameSettings f;
  f.camera = cam;
  f.width = width;
  f.height = height;
  double best_prt = 1e300, best_lambert = 1e300;
  for (int round = 0; round < 3; ++round) {
    f.shading = Shading::Prt;
    best_prt = std::min(best_prt, r.time_frames(f, frames));
    f.shading = Shading::Lambert;
    best_lambert = std::min(best_lambert, r.time_frames(f, frames));
  }
  nlohmann::json j;
  j["bench"] = "render";
  j["device"] = r.device_name();
  j["mesh"] = scene_path.empty() ? "procedural:sphere(400x251)" : scene_path;
  j["vertices"] = mesh.vertex_count();
  j["triangles"] = mesh.triangle_count();
  j["width"] = width;
  j["height"] = height;
  j["order"] = order;
  j["coeffs"] = K;
  j["frames_per_round"] = frames;
  j["rounds"] = 3;
  j["prt_ms"] = best_prt;
  j["lambert_ms"] = best_lambert;
  j["ratio"] = best_prt / best_lambert;
  j["target_ratio"] = 1.1;
  return j;
}

}  // namespace prt::cli
