// prtlab/cli/bench_render.h — `prtlab bench render`: PRT diffuse vs plain Lambert frame time.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "transfer/lesson_table.h"

namespace prt::cli {

/// Frame time of the PRT shading (order `order`, (order+1)² coefficients per vertex) and of
/// the Lambert variant of the same pipeline, on the same mesh in the same process, at
/// width×height. Mesh: the scene's (scene_path non-empty, with analytic transfer of its
/// vertex count) or a UV sphere of ≈`vertices` vertices (default 100k; `--vertices 1M` for the
/// scale figures of docs/report.md). ratio = median over alternating rounds of
/// prt_ms / lambert_ms (target ≤ 1.1).
nlohmann::json bench_render(const Lesson& lesson, const std::string& scene_path, int order,
                            int width, int height, int frames, size_t vertices = 100000);

/// The hybrid's frame time (docs/hybrid.md): PRT alone (order `order`, shadowed-transfer-shaped
/// synthetic T) vs the hybrid with k = 0…max_lights shadow-mapped lights, same mesh, same
/// process, width×height. Scene: scene_path (its mesh, camera and envmap: the lights are
/// extract_lights(count = max_lights) of it, padded with synthetic suns where it has fewer); ""
/// = bunny_city when `make models`/`make envmaps` supplied it, else a ball on a floor under
/// synthetic suns ("scene" in the JSON says which). Each round times one frame of every variant
/// — PRT, the hybrid at k = 0…max_lights with its maps kept (nothing moves), and k = 1 with its
/// map redrawn every frame (a turning environment) — in an order rotated each round, so a
/// background load slows them alike. ratio_k1 = median per-round hybrid k=1 / PRT (target
/// ≤ 1.5), ratio_k1_redrawn the same with the map redrawn; *_ms medians; load averages at
/// start and end.
nlohmann::json bench_render_hybrid(const Lesson& lesson, const std::string& scene_path, int order,
                                   int width, int height, int frames, int max_lights);

}  // namespace prt::cli
