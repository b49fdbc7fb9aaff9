#include "apps/viewer/viewer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include <GLFW/glfw3.h>
#include <glm/geometric.hpp>

#include "apps/viewer/capture.h"
#include "apps/viewer/frame_timer.h"
#include "apps/viewer/hybrid_lights.h"
#include "apps/viewer/input.h"
#include "apps/viewer/orbit_camera.h"
#include "apps/viewer/panel.h"
#include "apps/viewer/prt_source.h"
#include "apps/viewer/swapchain.h"
#include "apps/viewer/window.h"
#include "core/error.h"
#include "core/file_io.h"
#include "render/camera.h"
#include "render/gpu_wait.h"
#include "render/gpu_watchdog.h"
#include "render/mesh_pass.h"
#include "render/sky_pass.h"
#include "render/vk_check.h"
#include "scene/scene.h"
#include "sh/sh.h"
#include "sh/sh_rotation.h"

namespace prt {
namespace {

using viewer::View;
using Clock = std::chrono::steady_clock;

/// What one frame draws, decided before recording.
struct FrameDraw {
  Camera camera;
  glm::dmat3 light_rotation{1.0};
  float scale = 1;   ///< 2^exposure
  bool mesh = true;  ///< false while a shader does not compile (the sky still draws)
  vk::MeshShading shading = vk::MeshShading::Lambert;
  HybridMode hybrid = HybridMode::PrtOnly;  ///< the shading toggle (hybrid_lights.h)
  int coeffs = 0;                           ///< K' of the SH order shown (0: Lambert)
  double radius = 1;                        ///< the scene's bounding radius, for the clip planes
};

/// Records the sky, the mesh and the panel into one swapchain framebuffer.
void record_frame(VkCommandBuffer cmd, const vk::Swapchain& swapchain, uint32_t index,
                  const FrameDraw& d, vk::SkyPass& sky_pass, vk::MeshPass& mesh_pass,
                  viewer::HybridLights* hybrid, const viewer::ImGuiLayer& imgui) {
  const VkExtent2D ext = swapchain.extent();
  if (hybrid && d.mesh) hybrid->record_shadows(cmd, d.hybrid, mesh_pass);
  VkClearValue clears[2]{};
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = swapchain.render_pass();
  rp.framebuffer = swapchain.framebuffer(index);
  rp.renderArea = {{0, 0}, ext};
  rp.clearValueCount = 2;
  rp.pClearValues = clears;
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  VkViewport vp{0, 0, float(ext.width), float(ext.height), 0, 1};
  VkRect2D sc{{0, 0}, ext};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &sc);
  vk::SkyDrawParams sky;
  sky.ray_from_ndc = camera_ray_from_ndc(d.camera, int(ext.width), int(ext.height));
  sky.env_from_world = glm::mat3(glm::transpose(d.light_rotation));
  sky.scale = d.scale;
  sky_pass.draw(cmd, sky);
  if (d.mesh) {
    vk::MeshDrawParams m;
    m.view_proj = camera_projection(d.camera, int(ext.width), int(ext.height),
                                    camera_clip_for(d.camera, d.radius)) *
                  camera_view(d.camera);
    m.coeffs = d.coeffs;
    m.scale = d.scale;
    m.eye = glm::vec3(d.camera.eye);
    if (hybrid) hybrid->draw_params(m);
    m.lambert_dir =
        glm::normalize(glm::vec3(glm::mat3(d.light_rotation) * glm::vec3(0.3f, 1.0f, 0.5f)));
    mesh_pass.draw(cmd, d.shading, m);
  }
  imgui.record(cmd);
  vkCmdEndRenderPass(cmd);
}

/// One run of the viewer: the window, the device and passes, and the state the frames change.
class Session {
 public:
  Session(const ViewerOptions& opt, const viewer::ViewerScript* script);
  /// The frame loop; the process exit status.
  int run();

 private:
  void apply_input(const viewer::FrameInput& in, double dt);
  /// Hot reload: a changed lesson shader, new --prt arrays on disk.
  void poll_reloads();
  /// Loads the selected mode's arrays if needed and binds what the view shows.
  void update_data();
  /// The frame's shading, light and pipeline (a shader error is kept, not thrown).
  FrameDraw prepare_frame();
  /// Acquires, records, submits and presents; writes the screenshot. False when the swapchain
  /// was out of date (recreated, nothing drawn).
  bool present(FrameDraw d, const std::string& shot_path);

  const ViewerOptions& opt_;
  const Scene scene_;
  const Mesh mesh_;
  const EnvMap env_;
  viewer::PrtSource data_;
  viewer::Window window_;
  vk::Instance instance_;
  viewer::Surface surface_;
  vk::Device device_;
  vk::CommandPool pool_;
  std::unique_ptr<vk::Swapchain> swapchain_;
  vk::MeshPass mesh_pass_;
  vk::GpuWatchdog watchdog_;
  vk::SkyPass sky_pass_;
  viewer::ImGuiLayer imgui_;
  std::unique_ptr<viewer::HybridLights> hybrid_;  ///< made at the first load of --prt data
  VkCommandBuffer cmd_;
  vk::Fence in_flight_;
  vk::Semaphore acquired_, rendered_;

  viewer::ViewSettings s_;
  viewer::OrbitCamera orbit_;
  viewer::InputReader input_;
  viewer::FrameTimer timer_;
  viewer::ScriptRun script_;
  viewer::PanelStatus status_;
  /// The lesson file a save of which reloads ("" when the lesson's GLSL is built in).
  std::string lesson_file_;
  long long lesson_mtime_ = 0;
  std::optional<TransferMode> loaded_mode_;  ///< the mode whose arrays are loaded (or failed)
  std::optional<View> bound_view_;           ///< what the mesh pass has bound
  bool first_load_ = true;
  int screenshots_ = 0;
  double radius_ = 1;

  long long lesson_mtime_now() const {
    return lesson_file_.empty() ? 0 : file_mtime_ns(lesson_file_);
  }
};

Session::Session(const ViewerOptions& opt, const viewer::ViewerScript* script)
    : opt_(opt),
      scene_(load_scene(opt.scene)),
      mesh_(build_scene_mesh(scene_)),
      env_(build_scene_envmap(scene_)),
      data_(opt.prt_dir, opt.prt_ref_dir, scene_, mesh_, env_),
      window_(scene_.camera.width, scene_.camera.height, "prtlab view — " + scene_.name),
      instance_(vk::InstanceOptions{opt.validate, window_.vulkan_extensions()}),
      surface_(instance_.handle(), window_),
      device_(vk::select_physical_device(instance_.handle(), surface_.handle()),
              {VK_KHR_SWAPCHAIN_EXTENSION_NAME}),
      pool_(device_),
      swapchain_(std::make_unique<vk::Swapchain>(device_, surface_.handle(),
                                                 window_.framebuffer_extent())),
      mesh_pass_(device_, pool_, swapchain_->render_pass(), opt.shaders),
      sky_pass_(device_, pool_, swapchain_->render_pass(), opt.shaders),
      imgui_(window_.handle(), instance_, device_, pool_, swapchain_->render_pass(),
             static_cast<uint32_t>(swapchain_->image_count())),
      cmd_(pool_.allocate()),
      in_flight_(vk::make_fence(device_, true)),
      acquired_(vk::make_semaphore(device_)),
      rendered_(vk::make_semaphore(device_)),
      orbit_(viewer::OrbitCamera::through(scene_.camera)),
      script_(script ? *script : viewer::ViewerScript{}) {
  if (!swapchain_->srgb())
    std::fprintf(stderr, "prtlab view: no sRGB swapchain format; colours will look dark\n");
  mesh_pass_.set_mesh(mesh_);
  sky_pass_.set_envmap(env_);
  s_.exposure = static_cast<float>(scene_.render.exposure);
  for (int i = 0; i < 3; ++i)
    s_.light_deg[i] = static_cast<float>(scene_.render.light_rotation_deg[i]);
  s_.show_panel = opt.show_panel;
  s_.hybrid = opt.shading;
  if (!data_.empty()) s_.mode = data_.modes().front();
  lesson_file_ =
      opt.shaders.lesson_dir().empty() ? "" : opt.shaders.lesson_dir() + "/prt_diffuse.glsl";
  lesson_mtime_ = lesson_mtime_now();
  status_ = {device_.properties().deviceName,
             scene_.name,
             mesh_.vertex_count(),
             &data_.modes(),
             data_.has_reference(),
             opt.shaders.lesson_file_origin("prt_diffuse.glsl")};
  radius_ = 0.5 * mesh_.bounds().diagonal();
}

void Session::apply_input(const viewer::FrameInput& in, double dt) {
  orbit_.orbit(in.orbit_dx, in.orbit_dy);
  orbit_.zoom(in.wheel);
  s_.light_deg[1] += 0.5f * in.light_dx;
  s_.light_deg[0] += 0.5f * in.light_dy;
  if (in.quit) window_.close();
  if (in.toggle_panel) s_.show_panel = !s_.show_panel;
  if (in.cycle_shading && status_.have_lights)  // L: prt → hybrid → lights → prt
    s_.hybrid = static_cast<HybridMode>((static_cast<int>(s_.hybrid) + 1) % 3);
  if (in.reload) {  // R: the shaders and the --prt arrays (a new precompute run)
    lesson_mtime_ = -1;
    loaded_mode_.reset();
  }
  if (s_.auto_spin) s_.light_deg[1] = std::fmod(s_.light_deg[1] + float(30.0 * dt), 360.0f);
}

void Session::poll_reloads() {
  if (const long long m = lesson_mtime_now(); m != lesson_mtime_ || mesh_pass_.shaders_changed()) {
    lesson_mtime_ = m;
    vkDeviceWaitIdle(device_.handle());
    mesh_pass_.invalidate_pipelines();
    status_.shader_error.clear();
    script_.note_reload();
  }
  if (!data_.empty() && data_.changed_on_disk()) {
    loaded_mode_.reset();  // re-read by update_data
    script_.note_reload();
  }
}

void Session::update_data() {
  if (!data_.empty() && loaded_mode_ != s_.mode) {
    try {
      data_.load(s_.mode);
      status_.data_error.clear();
      s_.max_order = sh_order_of(static_cast<size_t>(data_.student().coeffs));
      s_.order = first_load_ ? s_.max_order : std::min(s_.order, s_.max_order);
      first_load_ = false;
      bound_view_.reset();
      if (!hybrid_)
        hybrid_ = std::make_unique<viewer::HybridLights>(device_, pool_, opt_.shaders, mesh_pass_,
                                                         opt_.prt_dir, scene_, mesh_, env_,
                                                         data_.student().coeffs);
      else  // a new precompute run: its lights (other ones, none, or some where none were)
        hybrid_->reload(opt_.prt_dir, scene_, mesh_, env_, data_.student().coeffs, mesh_pass_);
      status_.have_lights = hybrid_->available();
    } catch (const InputError& e) {  // e.g. a precompute run with another mesh: keep the old data
      status_.data_error = e.what();
      std::fprintf(stderr, "prtlab view: %s\n", e.what());
    }
    loaded_mode_ = s_.mode;
  }
  if (!data_.has_reference()) s_.view = View::Student;
  if (!data_.empty() && bound_view_ != s_.view) {
    data_.bind(mesh_pass_, s_.view);
    bound_view_ = s_.view;
  }
}

FrameDraw Session::prepare_frame() {
  FrameDraw d;
  d.light_rotation =
      rotation_from_euler_xyz_deg({s_.light_deg[0], s_.light_deg[1], s_.light_deg[2]});
  d.hybrid = status_.have_lights ? s_.hybrid : HybridMode::PrtOnly;
  if (!data_.empty())
    mesh_pass_.set_light(
        hybrid_ ? hybrid_->prepare(d.hybrid, d.light_rotation, data_.student(), opt_.rotate_light,
                                   mesh_pass_)
                : rotated_light_f32(data_.student(), d.light_rotation, opt_.rotate_light));
  d.shading = data_.empty()                 ? vk::MeshShading::Lambert
              : s_.view == View::Difference ? vk::MeshShading::PrtDifference
              : mesh_pass_.has_glossy()     ? vk::MeshShading::PrtGlossy
                                            : vk::MeshShading::Prt;
  d.shading = viewer::HybridLights::shading(d.hybrid, d.shading);
  if (status_.shader_error.empty()) {
    try {
      mesh_pass_.prepare(d.shading);
    } catch (const InputError& e) {
      status_.shader_error = e.what();
      std::fprintf(stderr, "prtlab view: %s\n", e.what());
    }
  }
  d.camera = orbit_.camera(scene_.camera);
  d.scale = static_cast<float>(std::exp2(s_.exposure));
  d.mesh = status_.shader_error.empty();
  d.coeffs = data_.empty() ? 0 : sh_count(s_.order);
  d.radius = radius_;
  return d;
}

bool Session::present(FrameDraw d, const std::string& shot_path) {
  VkFence f = in_flight_.get();
  uint32_t index = 0;
  watchdog_.arm(mesh_pass_.hang_note());  // acquire and present take no timeout on lavapipe
  const VkResult acq = vkAcquireNextImageKHR(device_.handle(), swapchain_->handle(), UINT64_MAX,
                                             acquired_.get(), VK_NULL_HANDLE, &index);
  watchdog_.disarm();
  if (acq == VK_ERROR_OUT_OF_DATE_KHR) {  // resized: the render passes stay compatible
    vkDeviceWaitIdle(device_.handle());
    swapchain_.reset();
    swapchain_ =
        std::make_unique<vk::Swapchain>(device_, surface_.handle(), window_.framebuffer_extent());
    return false;
  }
  if (acq != VK_SUBOPTIMAL_KHR) PRT_VK(acq);
  PRT_VK(vkResetFences(device_.handle(), 1, &f));
  std::optional<viewer::SwapchainShot> shot;
  if (!shot_path.empty())
    shot.emplace(device_, swapchain_->extent(), swapchain_->format(), shot_path);
  PRT_VK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  PRT_VK(vkBeginCommandBuffer(cmd_, &bi));
  record_frame(cmd_, *swapchain_, index, d, sky_pass_, mesh_pass_, hybrid_.get(), imgui_);
  if (shot) shot->record(cmd_, swapchain_->image(index));
  PRT_VK(vkEndCommandBuffer(cmd_));
  watchdog_.arm(mesh_pass_.hang_note());
  vk::submit_and_present(device_, *swapchain_, cmd_, index, acquired_.get(), rendered_.get(), f);
  watchdog_.disarm();
  if (shot) {
    vk::wait_fence_or_exit(device_.handle(), f, mesh_pass_.hang_note());
    shot->write();
  }
  instance_.check_validation("while drawing a frame");
  return true;
}

int Session::run() {
  int frame = 0;
  auto t_prev = Clock::now();
  while (!window_.should_close()) {
    glfwPollEvents();
    const auto now = Clock::now();
    if (script_.timed_out(now)) {
      std::fprintf(stderr,
                   "prtlab view: --screenshot-after-reload: no reload succeeded within "
                   "%lld s after %s (save %s or rerun precompute into --prt to trigger one)%s\n",
                   static_cast<long long>(viewer::ViewerScript::kReloadTimeout.count()),
                   script_.script().screenshot.c_str(), status_.lesson_shader.c_str(),
                   status_.shader_error.empty() ? "" : "; the last reload failed to compile");
      vkDeviceWaitIdle(device_.handle());
      return 1;
    }
    timer_.tick(std::chrono::duration<double>(now.time_since_epoch()).count());
    const double dt = std::chrono::duration<double>(now - t_prev).count();
    t_prev = now;
    imgui_.new_frame();
    const viewer::FrameInput in = input_.read(window_.handle());
    apply_input(in, dt);
    poll_reloads();
    // The previous frame is done with the buffers we replace. Bounded (render/gpu_wait.h): a
    // saved shader whose loop never ends would freeze the window for good.
    VkFence f = in_flight_.get();
    vk::wait_fence_or_exit(device_.handle(), f, mesh_pass_.hang_note());
    update_data();
    const FrameDraw d = prepare_frame();
    // Drawn with compiled shaders and arrays that loaded: what a reload screenshot waits for.
    const bool drawn_ok = status_.shader_error.empty() && status_.data_error.empty();
    status_.frame_s = timer_.median_s();
    status_.frame_samples = timer_.samples();
    // Say once why orbiting lags (docs/report.md, "Cost against size": lavapipe shades the
    // vertices on the CPU: 1.7 s a frame at 1M vertices, order 2, 1280x720 on a loaded 2-core
    // machine).
    if (frame == 30 && status_.frame_s > 0.1)
      std::fprintf(stderr,
                   "prtlab view: %.1f fps with %zu vertices on %s; orbiting will lag: the frame "
                   "time grows with the vertex count on a CPU Vulkan driver - use a GPU driver "
                   "or a coarser mesh to orbit smoothly\n",
                   1.0 / status_.frame_s, mesh_.vertex_count(), device_.properties().deviceName);
    const bool shot_key = viewer::draw_panel(s_, status_) || in.screenshot;
    imgui_.end_frame();
    std::string shot_path = script_.shot_for(frame, drawn_ok);
    if (shot_path.empty() && shot_key)
      shot_path = "prtlab_view_" + std::to_string(screenshots_ + 1) + ".png";
    if (!present(d, shot_path)) continue;
    if (!shot_path.empty() && shot_key) ++screenshots_;
    if (script_.finished_after(frame++, drawn_ok, Clock::now())) break;
  }
  vkDeviceWaitIdle(device_.handle());
  if (timer_.samples() > 0)
    std::fprintf(stderr, "prtlab view: %d frames, median frame time %.2f ms of the last %zu\n",
                 frame, 1e3 * timer_.median_s(), timer_.samples());
  return 0;
}

}  // namespace

int run_viewer(const ViewerOptions& options, const viewer::ViewerScript* script) {
  Session session(options, script);
  return session.run();
}

}  // namespace prt
