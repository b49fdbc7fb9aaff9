// prtlab/apps/report/hybrid_sweep.h — the report's hybrid section (docs/hybrid.md, docs/report.md):
// PRT alone vs the hybrid on a real scene, error against the truth and precompute time.
//
// On a scene (default assignments/scenes/bunny_city.json: the scanned bunny under city.exr's
// sun) and a small camera view of it:
//   truth     the per-pixel brute force with visibility (pixel_reference.h), evaluated as the sum
//             of two exact parts of the same integral (it is linear in L): the brute force over
//             the residual of extract_lights(count = 4), resampled to a 32² cubemap (the residual
//             is smooth: its sun is gone), plus the brute force over every texel the extraction
//             changed, at the map's own resolution (L − L_res there: the suns, texel by texel).
//   PRT only  prt_pixels with the full light at orders 2, 4, 8 (one shadowed transfer at order 8,
//             truncated, as `prtlab render --order`)
//   hybrid    for k = 0…4 lights: PRT of the residual + the k lights with shadow rays over each
//             light's disc (hybrid_reference.h, 16 rays), at orders 2, 4, 8
// with the seconds of each precompute stage (light extraction, residual projection, transfer),
// and the frame time on the renderer (hybrid_frame_times: lavapipe on a machine without a GPU).
// The targets of issue 14 are evaluated and recorded as measured (met or not).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/report/report_sweeps.h"
#include "envmap/envmap.h"
#include "mesh/mesh.h"
#include "scene/scene.h"
#include "transfer/lesson_table.h"

namespace prt {

/// Frame time of `prtlab render`'s frames at 1280×720, order 2, on the scene's mesh and camera:
/// PRT alone vs the hybrid with k = 0…n lights (n = extract_lights(count = 4) of env; the maps
/// drawn once), `rounds` rounds each timing every variant once in a rotated order; medians,
/// ratio_k1 = the median per-round hybrid k=1 / PRT (issue 14's target: ≤ 1.5), the load
/// average. {"available": false, "reason"} without a renderer or device (apps/common/
/// vulkan_frame.h). transfer: V × coeffs, light: coeffs × 3 (truncated to order 2 when drawn).
nlohmann::json hybrid_frame_times(const Lesson& lesson, const Mesh& mesh, const EnvMap& env,
                                  const std::vector<double>& albedo, const Camera& camera,
                                  const std::vector<double>& transfer, int coeffs,
                                  const std::vector<double>& light, int rounds);

/// The section's JSON: "scene", "pixels", "orders", "points" (one per mode, k and order: error,
/// seconds), "precompute_seconds", "frame_time" (hybrid_frame_times), "targets". A scene whose
/// files are missing (no `make models`) → {"skipped": reason}.
nlohmann::json sweep_hybrid(const Lesson& lesson, const std::string& scene_path,
                            const SweepOptions& opt);

}  // namespace prt
