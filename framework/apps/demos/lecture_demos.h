// prtlab/apps/demos/lecture_demos.h — the figures of the PRT lecture, reproduced as images with
// a one-line caption each (`prtlab demo`, docs/lecture-demos.md).
//
//   sh-basis        Y_lm for l ≤ 4 as lat-long maps, diverging colours (blue < 0 < red)
//   envmap-orders   an envmap beside its SH reconstruction at orders 0, 1, 2, 4, 8
//   irradiance      exact irradiance vs irradiance maps of order 0/1/2, with RMS error
//   filtering       the product integral as a low-pass filter: envmap, cosine kernel, result
//   shadowing       unshadowed vs shadowed vs interreflected PRT (default scene)
//   brute-vs-prt    per-pixel brute force vs PRT: images, |difference|, times and error
//   light-rotation  8 frames of the environment turned about +Y (SH rotation), + frames.gif
//   hybrid-shadow, shadow-map-cost  the hybrid's two figures (apps/demos/hybrid_demos.h)
// Scene renders (shadowing, light-rotation, brute-vs-prt's Vulkan image) are `prtlab render`'s
// headless Vulkan frames (apps/common/vulkan_frame.h VulkanPrtView: same camera, light, transfer)
// when the build has the renderer (PRTLAB_WITH_RENDER) and a device opens; otherwise (the ASan
// build, no device; PRTLAB_VK_DEVICE=<no match> forces it) the CPU rasteriser of the same
// per-vertex dot products (analysis/pixel_reference.h), so demos run anywhere. Each caption
// ends in "drawn by: Vulkan (device)" or "drawn by: CPU rasteriser (reason)". brute-vs-prt's
// |difference| always uses the CPU PRT image: the brute force's own pixels. Exposures come from
// CPU images in both paths, so a Vulkan figure and its CPU fallback are directly comparable.
#pragma once

#include <string>
#include <vector>

#include "transfer/lesson_table.h"

namespace prt {

struct DemoResult {
  std::string name, caption;
  std::vector<std::string> images;  ///< file names inside the output directory
};

struct DemoInfo {
  const char* name;
  const char* summary;
};
/// The demos in gallery order.
const std::vector<DemoInfo>& lecture_demos();

/// Runs one demo, writing its images into out_dir (created). Unknown name → InputError
/// (field "demo", listing the names). repo_root: for assets/ and assignments/scenes/.
DemoResult run_lecture_demo(const std::string& name, const std::string& out_dir,
                            const Lesson& lesson, const std::string& repo_root);

/// The real HDR the demos use from envmap_dir (assets/envmaps, filled by `make envmaps`): the
/// first *.exr whose name contains "courtyard", else the first *.exr in name order; "" when
/// there is none (the demos then use the procedural sky).
std::string demo_envmap_file(const std::string& envmap_dir);

/// out_dir/index.html: every result's images with its caption (atomic write).
void write_demo_gallery(const std::string& out_dir, const std::vector<DemoResult>& results);

}  // namespace prt
