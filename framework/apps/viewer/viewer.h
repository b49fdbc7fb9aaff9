// prtlab/apps/viewer/viewer.h — the interactive PRT viewer (GLFW window + Vulkan swapchain + Dear
// ImGui from Debian's libimgui-dev, whose libimgui.a has the GLFW and Vulkan backends built in).
//
// The same mesh and sky passes as the headless renderer (render/mesh_pass.h, sky_pass.h), drawn
// into the swapchain. Its parts, one file each: window.h (GLFW window, surface), input.h (mouse
// and keys, no callbacks of its own), orbit_camera.h, panel.h (ImGui panel and context),
// frame_timer.h (the frame time shown), prt_source.h (the --prt arrays, polled), capture.h
// (screenshots), viewer_script.h (scripted runs for tests), swapchain.h.
// Controls (the panel; mouse and keys when the panel does not want them):
//   left drag   orbit the camera around the scene camera's target; wheel: zoom
//   right drag  rotate the light (and the background with it); "auto-spin" turns it about +Y
//   panel       transfer mode, SH order truncation 0..N, exposure, light rotation X/Y/Z,
//               student / reference / difference (with --prt-ref), the frame time
//   P screenshot to prtlab_view_<n>.png   R reload shaders and --prt data   H hide the panel
//   L / panel "shading"  PRT only / hybrid / lights only when --prt has lights (docs/hybrid.md;
//               hybrid_lights.h): the lights turn with the environment
//   Esc quit
// Hot reload: the lesson's prt_diffuse.glsl (and prt_glossy.glsl when shown) are polled each
// frame (mtime); a compile error is printed to stderr once, shown in the panel, and the mesh is
// hidden until a later save compiles (the sky keeps drawing). The lesson directory is
// render/shader_library.h's ($PRTLAB_SHADER_DIR overrides it); the framework's shaders are
// built into the binary and do not change. A failed compile is retried on R or a save of the
// lesson file (the failed pipeline has no files left to poll).
// Data reload: the files of the shown --prt/--prt-ref arrays are polled too, so a new
// precompute run into --prt appears by itself; arrays that do not fit the scene are reported
// once and the previous ones stay.
// Without --prt the mesh is shaded with the Lambert variant (no PRT data needed).
#pragma once

#include <string>

#include "analysis/hybrid_reference.h"
#include "apps/viewer/viewer_script.h"
#include "render/prt_arrays.h"
#include "render/shader_library.h"

namespace prt {

struct ViewerOptions {
  std::string scene;
  std::string prt_dir;         ///< "" = no PRT data (Lambert)
  std::string prt_ref_dir;     ///< "" = no reference (no student/reference/difference switch)
  ShaderLibrary shaders;       ///< lesson_shader_library(lesson…) (render/shader_library.h)
  LightRotation rotate_light;  ///< the lesson's (transfer/light_rotation.h); empty: ShRotation
  bool show_panel = true;      ///< false: --no-ui (H shows it again)
  HybridMode shading = HybridMode::PrtOnly;  ///< --shading: the start of the L toggle
  bool validate = false;
};

/// Runs until the window closes, or as `script` says (tests; null: interactive). Returns the
/// process exit status.
int run_viewer(const ViewerOptions& options, const viewer::ViewerScript* script = nullptr);

}  // namespace prt
