// prtlab/cli/render_args.h — options shared by `render`, `view` and `bench render`.
#pragma once

#include <string>

#include "cli/command.h"
#include "render/prt_arrays.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "transfer/lesson_table.h"

namespace prt::cli {

/// The transfer mode to show: --mode if given (must be a known mode), else the scene's first.
std::string transfer_mode_arg(const Args& args, const Scene& scene);

/// Renderer options for the lesson: shaders from lesson.shader_dir (or $PRTLAB_SHADER_DIR), the
/// light turned by the lesson's Part 6 (transfer/light_rotation.h), validation from --validate.
RendererOptions renderer_options(const Lesson& lesson, bool validate);

/// --shading prt | hybrid | lights (HybridMode's names; default prt) as the renderer's Shading.
Shading hybrid_shading_arg(const Args& args);

/// The hybrid's arrays of DIR (render/prt_arrays.h, read with the others) into the renderer,
/// with the scene's vertex albedo; InputError naming DIR/meta.json when DIR has no lights
/// (precompute's note).
void set_hybrid(HeadlessRenderer& renderer, const HybridArrays& h, const std::string& dir,
                const Scene& scene, const Mesh& mesh);

/// The lesson's light rotation as the renderer and the viewer take it (prt_arrays.h).
LightRotation lesson_light_rotation(const Lesson& lesson);

}  // namespace prt::cli
