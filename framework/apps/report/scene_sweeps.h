// prtlab/apps/report/scene_sweeps.h — the report's sections that need precompute (sections (b),
// (c), (d) and "leave out what a scene does not need" of docs/report.md). Each returns JSON
// for DIR/data.json; every point has its error and its wall time.
//
//   sweep_transfer       (b) shadowed transfer error vs samples per vertex, against a
//                        high-sample reference; interreflected transfer vs bounce count
//                        against a many-bounce one, with the per-bounce increment (the
//                        convergence criterion) — on small procedural scenes.
//   sweep_image          (c) a small camera view of a scene: PRT (orders 1…8) vs brute force
//                        per pixel (pixel_reference.h), with precompute time, transfer memory
//                        and frame time per order (CPU dot products, and the headless Vulkan
//                        frame of vulkan_frame.h: "frame_ms", null + reason without a device);
//                        (d) brute force per frame vs PRT per frame, measured per vertex and
//                        per pixel, and vs the Vulkan frame; and the --error-budget choice.
//   scene_stages         for each scene file: the precompute stages run / skipped / cached
//                        (run_precompute's StageRecords = meta.json "stages").
// The lesson (reference or student) is passed in: the CLI gives the one its binary was built with.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/report/report_sweeps.h"
#include "transfer/lesson_table.h"

namespace prt {

nlohmann::json sweep_transfer(const Lesson& lesson, const SweepOptions& opt);

/// error_budget ≤ 0: no budget search. scene_path: the scene whose mesh, materials, envmap and
/// camera are used (the envmap is resampled to a small cubemap so that brute force visits every
/// texel of the same map PRT projects).
nlohmann::json sweep_image(const Lesson& lesson, const std::string& scene_path,
                           const SweepOptions& opt, double error_budget);

nlohmann::json scene_stages(const Lesson& lesson, const std::vector<std::string>& scene_paths,
                            const SweepOptions& opt);

}  // namespace prt
