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

}  // namespace prt::cli
