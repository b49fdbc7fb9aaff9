// prtlab/apps/common/vulkan_frame.cpp — see vulkan_frame.h.
#include "apps/common/vulkan_frame.h"

#include <algorithm>
#include <exception>

#ifdef PRTLAB_APPS_WITH_RENDER
#include "render/renderer.h"
#include "render/shader_library.h"
#include "transfer/light_rotation.h"
#endif

namespace prt {

using nlohmann::json;

#ifdef PRTLAB_APPS_WITH_RENDER

struct VulkanPrtView::Impl {
  HeadlessRenderer renderer;
  size_t vertices = 0;

  static RendererOptions options(const Lesson& lesson) {
    RendererOptions o;
    o.shaders = lesson_shader_library(lesson.name, lesson.shaders);
    o.rotate_light = [lesson](const glm::dmat3& R, int order, const double* in, double* out) {
      rotate_light_rgb(lesson, R, order, in, out);
    };
    return o;
  }
  explicit Impl(const Lesson& lesson) : renderer(options(lesson)) {}

  static FrameSettings frame(const Camera& cam, int width, int height, int order,
                             const glm::dmat3& R, HybridMode mode = HybridMode::PrtOnly,
                             int lights = -1) {
    FrameSettings f;
    f.camera = cam;
    f.width = width;
    f.height = height;
    f.shading = mode == HybridMode::Hybrid       ? Shading::Hybrid
                : mode == HybridMode::LightsOnly ? Shading::Lights
                                                 : Shading::Prt;
    f.lights = lights;
    f.order = order;
    f.light_rotation = R;
    return f;
  }
};

VulkanPrtView::VulkanPrtView(const Mesh& mesh, const EnvMap& env, const Lesson& lesson) {
  try {
    impl_ = std::make_unique<Impl>(lesson);
    device_ = impl_->renderer.device_name();
    impl_->renderer.set_envmap(env);
    impl_->renderer.set_mesh(mesh);
    impl_->vertices = mesh.vertex_count();
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void VulkanPrtView::set_prt(const std::vector<double>& transfer, int coeffs,
                            const std::vector<double>& light) {
  if (!impl_) return;
  try {
    PrtArrays prt;
    prt.coeffs = coeffs;
    prt.vertices = impl_->vertices;
    prt.transfer.assign(transfer.begin(), transfer.end());  // double → float32, as on disk
    prt.light = light;
    prt.transfer_file = "transfer (in memory, apps/common/vulkan_frame.h)";
    prt.light_file = "light (in memory, apps/common/vulkan_frame.h)";
    impl_->renderer.set_prt(prt);
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void VulkanPrtView::set_lights(const std::vector<ExtractedLight>& lights,
                               const std::vector<double>& residual,
                               const std::vector<double>& albedo) {
  if (!impl_) return;
  try {
    impl_->renderer.set_lights(lights, residual, albedo,
                               "lights (in memory, apps/common/vulkan_frame.h)");
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

std::optional<Image> VulkanPrtView::render(const Camera& cam, int width, int height, int order,
                                           const glm::dmat3& R, HybridMode mode, int lights) {
  if (!impl_) return std::nullopt;
  try {
    return impl_->renderer.render(Impl::frame(cam, width, height, order, R, mode, lights));
  } catch (const std::exception& e) {
    fail(e.what());
    return std::nullopt;
  }
}

std::optional<double> VulkanPrtView::frame_ms(const Camera& cam, int width, int height, int order,
                                              int reps, HybridMode mode, int lights) {
  if (!impl_) return std::nullopt;
  try {
    const FrameSettings f = Impl::frame(cam, width, height, order, glm::dmat3(1.0), mode, lights);
    impl_->renderer.time_frames(f, 1,
                                true);  // warm-up: builds this order's pipeline state, fills caches
    std::vector<double> t;
    for (int i = 0; i < std::max(1, reps); ++i)
      t.push_back(impl_->renderer.time_frames(f, 1, false));
    std::sort(t.begin(), t.end());
    const size_t n = t.size();
    return n % 2 ? t[n / 2]
                 : 0.5 * (t[n / 2 - 1] + t[n / 2]);  // median: robust to a background build
  } catch (const std::exception& e) {
    fail(e.what());
    return std::nullopt;
  }
}

void VulkanPrtView::fail(const std::string& what) {
  reason_ = "no Vulkan frame: " + what;
  impl_.reset();
}

#else  // built without the renderer: never available

struct VulkanPrtView::Impl {};

VulkanPrtView::VulkanPrtView(const Mesh&, const EnvMap&, const Lesson&)
    : reason_("built without the renderer (PRTLAB_WITH_RENDER=OFF)") {}
void VulkanPrtView::set_prt(const std::vector<double>&, int, const std::vector<double>&) {}
void VulkanPrtView::set_lights(const std::vector<ExtractedLight>&, const std::vector<double>&,
                               const std::vector<double>&) {}
std::optional<Image> VulkanPrtView::render(const Camera&, int, int, int, const glm::dmat3&,
                                           HybridMode, int) {
  return std::nullopt;
}
std::optional<double> VulkanPrtView::frame_ms(const Camera&, int, int, int, int, HybridMode, int) {
  return std::nullopt;
}
void VulkanPrtView::fail(const std::string& what) { reason_ = what; }

#endif

VulkanPrtView::~VulkanPrtView() = default;

json vulkan_frame_times(const VulkanFrameInputs& in) {
  VulkanPrtView view(*in.mesh, *in.env, in.lesson ? *in.lesson : Lesson{});
  view.set_prt(in.transfer, in.coeffs, in.light);
  const int reps = std::max(1, in.reps);
  json ms = json::object();
  for (int N = 1; N <= in.max_order && view.available(); ++N)
    if (const auto t = view.frame_ms(in.camera, in.width, in.height, N, reps))
      ms[std::to_string(N)] = *t;
  if (!view.available())
    return {{"available", false}, {"frame_ms", nullptr}, {"reason", view.reason()}};
  return {{"available", true},
          {"device", view.device_name()},
          {"reps", reps},
          {"width", in.width},
          {"height", in.height},
          {"frame_ms", ms},
          {"note",
           "median of reps frames after one warm-up (submit + wait, no readback); order "
           "truncation of the highest order's data"}};
}

}  // namespace prt
