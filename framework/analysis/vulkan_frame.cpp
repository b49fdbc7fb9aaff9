// prtlab/analysis/vulkan_frame.cpp — see vulkan_frame.h.
#include "analysis/vulkan_frame.h"

#include <algorithm>
#include <exception>

#ifdef PRTLAB_ANALYSIS_WITH_RENDER
#include "render/renderer.h"
#include "render/shader_paths.h"
#endif

namespace prt {

using nlohmann::json;

json vulkan_frame_times(const VulkanFrameInputs& in) {
#ifndef PRTLAB_ANALYSIS_WITH_RENDER
  (void)in;
  return {{"available", false}, {"frame_ms", nullptr},
          {"reason", "built without the renderer (PRTLAB_WITH_RENDER=OFF)"}};
#else
  try {
    RendererOptions o;
    o.shaders = resolve_shader_paths(in.lesson_shader_dir);
    HeadlessRenderer r(o);
    PrtArrays prt;
    prt.coeffs = in.coeffs;
    prt.vertices = in.mesh->vertex_count();
    prt.transfer.assign(in.transfer.begin(), in.transfer.end());  // double → float32, as on disk
    prt.light = in.light;
    prt.transfer_file = "report: shadowed transfer (in memory)";
    prt.light_file = "report: light (in memory)";
    r.set_envmap(*in.env);
    r.set_mesh(*in.mesh);
    r.set_prt(prt);
    FrameSettings f;
    f.camera = in.camera;
    f.width = in.width;
    f.height = in.height;
    f.shading = Shading::Prt;
    const int reps = std::max(1, in.reps);
    json ms = json::object();
    for (int N = 1; N <= in.max_order; ++N) {
      f.order = N;
      r.time_frames(f, 1, true);  // warm-up: builds this order's pipeline state, fills caches
      std::vector<double> t;
      for (int i = 0; i < reps; ++i) t.push_back(r.time_frames(f, 1, false));
      std::sort(t.begin(), t.end());
      const size_t n = t.size();
      ms[std::to_string(N)] = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
    }
    return {{"available", true}, {"device", r.device_name()}, {"reps", reps},
            {"width", in.width}, {"height", in.height}, {"frame_ms", ms},
            {"note", "median of reps frames after one warm-up (submit + wait, no readback); order "
                     "truncation of the highest order's data"}};
  } catch (const std::exception& e) {
    return {{"available", false}, {"frame_ms", nullptr}, {"reason", std::string("no Vulkan frame: ") + e.what()}};
  }
#endif
}

}  // namespace prt
