// prtlab/analysis/vulkan_frame.h — the report's headless Vulkan frame time per SH order
// (sections (c) and (d) of docs/report.md).
//
// The same mesh, envmap, camera and image size as the CPU image of sweep_image, drawn with
// render/renderer.h's HeadlessRenderer (Shading::Prt, identity light rotation): the transfer of
// the highest order is uploaded once and each order N is drawn with FrameSettings::order = N
// (K' = (N+1)² coefficients of the same data). Per order: one untimed warm-up frame, then
// `reps` timed frames (HeadlessRenderer::time_frames(frame, 1, false): submit, wait, no
// readback); frame_ms is their median (robust to a background build on a shared machine).
//
// No renderer in this build (PRTLAB_WITH_RENDER=OFF: the ASan build) or no Vulkan device (the
// HeadlessRenderer constructor or a frame throws): "frame_ms": null with "reason", never an
// exception — the rest of the report goes on.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "envmap/envmap.h"
#include "mesh/mesh.h"
#include "scene/scene.h"

namespace prt {

struct VulkanFrameInputs {
  const Mesh* mesh = nullptr;
  const EnvMap* env = nullptr;
  Camera camera;
  int width = 0, height = 0;
  std::vector<double> transfer;  ///< V × coeffs, row-major (the highest order's transfer)
  int coeffs = 0;                ///< (max_order+1)²
  std::vector<double> light;     ///< coeffs × 3, row-major
  int max_order = 0;
  int reps = 5;                  ///< timed frames per order (≥ 1)
  std::string lesson_shader_dir; ///< Lesson::shader_dir (prt_diffuse.glsl), as render_args does
};

/// {"available": true, "device": name, "reps": n, "frame_ms": {"1": ms, …, "N": ms}} or
/// {"available": false, "frame_ms": null, "reason": why}.
nlohmann::json vulkan_frame_times(const VulkanFrameInputs& in);

}  // namespace prt
