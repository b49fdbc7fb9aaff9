// prtlab/apps/viewer/panel.h — the viewer's Dear ImGui panel and the ImGui context behind it.
//
// The panel sits in the top-left corner and stays narrow (fixed item widths, the long lines —
// device, shader path — folded under "info"), so that at a scene's default window size it
// does not cover the object in the middle of the view (test_viewer_ui.py measures it on the
// default scene). H or --no-ui hides it, for screenshots. The frame time it shows is the
// median of the last frames' intervals (frame_timer.h), labelled "frame": it is not a GPU time.
#pragma once

#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "analysis/hybrid_reference.h"
#include "apps/viewer/prt_source.h"
#include "render/vk_context.h"
#include "render/vk_resources.h"
#include "scene/scene.h"

struct GLFWwindow;

namespace prt::viewer {

/// Everything the panel changes.
struct ViewSettings {
  TransferMode mode = TransferMode::Unshadowed;
  int order = 0, max_order = 0;    ///< SH order shown (truncation) and the data's
  float exposure = 0;              ///< stops
  float light_deg[3] = {0, 0, 0};  ///< light (and background) rotation, XYZ Euler degrees
  bool auto_spin = false;          ///< turn the light about +Y, 30°/s
  View view = View::Student;
  HybridMode hybrid = HybridMode::PrtOnly;  ///< "shading" (key L), when the data has lights
  bool show_panel = true;                   ///< false: H or --no-ui
};

/// What the panel reports (read only).
struct PanelStatus {
  std::string device, scene;
  size_t vertices = 0;
  const std::vector<TransferMode>* modes = nullptr;  ///< empty or null: no --prt (Lambert)
  bool have_reference = false;
  std::string lesson_shader;  ///< where prt_diffuse.glsl comes from (ShaderLibrary)
  std::string shader_error, data_error;
  double frame_s = 0;        ///< median frame interval, 0 before two frames
  size_t frame_samples = 0;  ///< how many intervals it is the median of
  bool have_lights = false;  ///< --prt has lights.npy: the shading toggle is offered
};

/// Draws the panel when settings.show_panel (between ImGui::NewFrame and ImGui::Render).
/// Returns true when its screenshot button was pressed.
bool draw_panel(ViewSettings& settings, const PanelStatus& status);

/// The ImGui context with its GLFW and Vulkan backends for one window and render pass (RAII:
/// the backends are shut down and the context destroyed with it).
class ImGuiLayer {
 public:
  ImGuiLayer(GLFWwindow* window, const vk::Instance& instance, const vk::Device& device,
             const vk::CommandPool& pool, VkRenderPass render_pass, uint32_t image_count);
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  /// Starts the ImGui frame (input.h and draw_panel read and write it after this).
  void new_frame();
  /// Ends it (ImGui::Render): before the swapchain image is acquired, so that a frame skipped
  /// for an out-of-date swapchain still ends its ImGui frame.
  void end_frame();
  /// The ended frame's draw data into cmd (inside the render pass).
  void record(VkCommandBuffer cmd) const;

 private:
  vk::DescriptorPool pool_;
};

}  // namespace prt::viewer
