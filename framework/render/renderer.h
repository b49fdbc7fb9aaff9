// prtlab/render/renderer.h — headless rendering of a PRT scene into an Image.
//
// The renderer the CLI, the tests and the grader use: no window, no Vulkan types in this header
// (Sascha Willems' renderheadless pattern: instance → device → offscreen attachments → draw →
// fence → copy to host-visible memory). One frame:
//   1. background: the envmap cube along each view ray, turned by the light rotation R
//      (sky_pass.h), drawn without depth;
//   2. the mesh: per-vertex B = Σ_{k<K'} T_k L'_k with L' = the light rotated by R
//      (RendererOptions::rotate_light: the lesson's, transfer/light_rotation.h, in the CLI),
//      Gouraud-interpolated (mesh_pass.h).
//   The hybrid (docs/hybrid.md; Shading::Hybrid / Lights after set_lights): first one depth pass
//      per light into its shadow map (render/shadow_pass.h), then the mesh with
//      B = Σ T_k R'_k (R' = the residual's SH, rotated like the light) Gouraud-interpolated,
//      plus Σ_j (ρ/π) E_j V_j max(0, n·R ω_j) per fragment, V_j by PCF from map j.
//      Shading::Prt never draws a shadow map: a frame without the hybrid is the same bytes as
//      before it existed.
// Output: linear radiance, RGB float, row 0 at the top (image/image.h). Exposure and the tone
// map are the PNG writer's business (image/png_io.h); nothing is clamped here.
// Determinism: the same inputs give the same bytes (no time-dependent state; lavapipe
// rasterises deterministically; tests/render_test.cpp checks it).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "envmap/envmap.h"
#include "image/image.h"
#include "lights/light_extraction.h"
#include "mesh/mesh.h"
#include "render/prt_arrays.h"
#include "render/shader_library.h"
#include "scene/scene.h"

namespace prt {

enum class Shading {
  Prt,      ///< PRT diffuse (the lesson's prt_shade_diffuse)
  Lambert,  ///< max(0, n·l) with a fixed light direction: the bench's baseline
  Hybrid,   ///< PRT of the residual + the shadow-mapped lights (set_lights; docs/hybrid.md)
  Lights,   ///< the shadow-mapped lights alone
};

struct FrameSettings {
  Camera camera;  ///< eye, target, up, vertical fov
  int width = 512, height = 512;
  Shading shading = Shading::Prt;
  int order = -1;                         ///< SH order truncation N' (K' = (N'+1)²); -1 = all of K
  glm::dmat3 light_rotation{1.0};         ///< R: environment and light SH turned by R
  bool background_only = false;           ///< skip the mesh
  glm::dvec3 lambert_dir{0.0, 1.0, 0.0};  ///< Lambert: direction to the light (normalised here)
  int lights = -1;  ///< Hybrid / Lights: the first this many of set_lights' lights (-1: all)
  /// Hybrid / Lights: draw the shadow maps this frame even if nothing moved (they are redrawn
  /// only when the lights, their rotation or the mesh changed; the bench's dynamic case).
  bool redraw_shadow_maps = false;
  /// Hybrid / Lights: draw every triangle with the shadow-map taps, also those the shadow pass
  /// found need none (render/shadow_pass.h, "Triangles without taps"), in the same order: the
  /// control the tests and `prtlab bench render --hybrid` compare the split with.
  bool taps_everywhere = false;
};

struct RendererOptions {
  bool validate = false;       ///< VK_LAYER_KHRONOS_validation; any message throws (exit 3)
  ShaderLibrary shaders;       ///< lesson_shader_library(lesson…) in the CLI (shader_library.h)
  LightRotation rotate_light;  ///< how R turns the light (prt_arrays.h); empty: ShRotation
};

class HeadlessRenderer {
 public:
  explicit HeadlessRenderer(const RendererOptions& options);
  ~HeadlessRenderer();
  HeadlessRenderer(const HeadlessRenderer&) = delete;
  HeadlessRenderer& operator=(const HeadlessRenderer&) = delete;

  /// The Vulkan device in use ("llvmpipe (LLVM 15.0.6, 256 bits)" on lavapipe).
  std::string device_name() const;
  /// After a Hybrid or Lights frame: how many of the triangles the frame's k lights split were
  /// for the shadow-map taps and how many not (render/shadow_pass.h, "Triangles without
  /// taps"); {0, 0} if that k has no split (the first frame after a map was drawn has none).
  std::array<size_t, 2> hybrid_split() const;

  void set_mesh(const Mesh& mesh);
  void set_envmap(const EnvMap& env);
  /// Validated against the mesh set before (validate_prt_arrays).
  void set_prt(const PrtArrays& prt);
  /// Glossy materials (docs/glossy.md), after set_prt and only for scenes that have them:
  /// matrices [Vg, K, K], row of each mesh vertex (−1: diffuse), lobe factors [Vg, bands]
  /// (glossy/glossy_arrays.h builds them). Shading::Prt then shades glossy vertices with the
  /// glossy shader. set_mesh / set_prt drop them.
  void set_glossy(const std::vector<float>& matrices, const std::vector<int32_t>& rows,
                  const std::vector<float>& factors, int bands, const std::string& source);
  /// The same with binary16 matrices (glossy_arrays.h half_matrices: padded to an even count).
  void set_glossy_f16(const std::vector<uint16_t>& half_matrices, const std::vector<int32_t>& rows,
                      const std::vector<float>& factors, int bands, const std::string& source);

  /// The hybrid's inputs (docs/hybrid.md), after set_prt: the lights as extracted (unrotated,
  /// lights.npy; at most 4, brightest first), the residual's SH [K, 3] with the transfer's K
  /// (light_residual.npy, unrotated) and ρ per mesh vertex (the scene's vertex albedo: PRT has
  /// it inside T, the lights need it). Shading::Hybrid and Lights need it; set_mesh and set_prt
  /// drop it. The lights turn with FrameSettings::light_rotation R (directions R·ω_j), the
  /// residual as the light does (RendererOptions::rotate_light). source: for errors.
  void set_lights(const std::vector<ExtractedLight>& lights,
                  const std::vector<double>& residual_light, const std::vector<double>& albedo,
                  const std::string& source);
  bool has_lights() const;

  /// Render one frame and read it back. Needs set_envmap; set_mesh and (for Shading::Prt)
  /// set_prt unless background_only. order > the data's order is an InputError.
  Image render(const FrameSettings& frame);

  /// Bench: `frames` frames back to back (each submitted and waited for, no readback), after
  /// one untimed warm-up frame unless warm_up is false (the caller already drew this variant:
  /// the pipeline exists and the caches are as warm as they get). Returns the mean
  /// milliseconds per frame.
  double time_frames(const FrameSettings& frame, int frames, bool warm_up = true);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prt
