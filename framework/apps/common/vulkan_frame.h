// prtlab/apps/common/vulkan_frame.h — the report's headless Vulkan frame time per SH order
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
//
// VulkanPrtView: the same renderer for the lecture demos' scene images (lecture_demos.h), with
// the same never-throw contract: available() false and reason() instead of an exception, and
// the caller draws on the CPU (pixel_reference.h) and says so in its caption.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <nlohmann/json.hpp>

#include "analysis/hybrid_reference.h"
#include "envmap/envmap.h"
#include "image/image.h"
#include "mesh/mesh.h"
#include "scene/scene.h"
#include "transfer/lesson_table.h"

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
  int reps = 5;                    ///< timed frames per order (≥ 1)
  const Lesson* lesson = nullptr;  ///< its shader_dir (prt_diffuse.glsl), as render_args does
};

/// {"available": true, "device": name, "reps": n, "frame_ms": {"1": ms, …, "N": ms}} or
/// {"available": false, "frame_ms": null, "reason": why}.
nlohmann::json vulkan_frame_times(const VulkanFrameInputs& in);

/// Headless Vulkan frames of in-memory PRT data: render/renderer.h's HeadlessRenderer behind a
/// header without renderer types, so it also compiles in the ASan build (where it is never
/// available). Frames are exactly `prtlab render`'s: background = the envmap cube along the view
/// ray turned by R, mesh = per-vertex Σ_k T_k L'_k Gouraud-interpolated, L' = the light rotated
/// by R (FrameSettings::light_rotation). Linear RGB, row 0 at the top (image/image.h).
class VulkanPrtView {
 public:
  /// Opens the device and uploads mesh and envmap (copied to the GPU; neither need outlive
  /// this). lesson: its shader_dir and its light rotation (Part 6 for bands 1–2,
  /// transfer/light_rotation.h), as render_args does; copied. Never throws: a missing renderer
  /// or device leaves available() false with reason() set.
  VulkanPrtView(const Mesh& mesh, const EnvMap& env, const Lesson& lesson);
  ~VulkanPrtView();
  VulkanPrtView(const VulkanPrtView&) = delete;
  VulkanPrtView& operator=(const VulkanPrtView&) = delete;

  /// True while every call so far succeeded.
  bool available() const { return reason_.empty(); }
  /// Why not available: "built without the renderer (PRTLAB_WITH_RENDER=OFF)" or
  /// "no Vulkan frame: <what the renderer threw>"; empty when available.
  const std::string& reason() const { return reason_; }
  /// HeadlessRenderer::device_name(); empty when the device never opened.
  const std::string& device_name() const { return device_; }

  /// Uploads transfer (V × coeffs, row-major; double → float32, as on disk) and the unrotated
  /// light (coeffs × 3). Checked against the mesh (validate_prt_arrays); a failure, like every
  /// failure here, ends availability (reason() names it).
  void set_prt(const std::vector<double>& transfer, int coeffs, const std::vector<double>& light);
  /// The hybrid's inputs after set_prt (HeadlessRenderer::set_lights: unrotated lights, the
  /// residual's SH coeffs × 3, ρ per vertex); a failure ends availability.
  void set_lights(const std::vector<ExtractedLight>& lights, const std::vector<double>& residual,
                  const std::vector<double>& albedo);
  /// One frame with the data of the last set_prt: order N' (K' = (N'+1)² coefficients, −1 =
  /// all), light and background turned by R; mode Hybrid / LightsOnly (after set_lights) with
  /// the first `lights` lights (−1: all) as shadow maps. Empty when not available (or this
  /// frame failed).
  std::optional<Image> render(const Camera& cam, int width, int height, int order,
                              const glm::dmat3& R = glm::dmat3(1.0),
                              HybridMode mode = HybridMode::PrtOnly, int lights = -1);
  /// The frame time of render() without readback, in ms: the median of `reps` (≥ 1) frames
  /// after one warm-up, as vulkan_frame_times measures it. Empty when not available.
  std::optional<double> frame_ms(const Camera& cam, int width, int height, int order, int reps,
                                 HybridMode mode = HybridMode::PrtOnly, int lights = -1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;  ///< null when not available
  std::string reason_, device_;
  void fail(const std::string& what);
};

}  // namespace prt
