// prtlab/cli/render_args.h — options shared by `render`, `view` and `bench render`.
#pragma once

#include <string>

#include "cli/command.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace prt::cli {

/// The transfer mode to show: --mode if given (must be a known mode), else the scene's first.
std::string transfer_mode_arg(const Args& args, const Scene& scene);

/// Renderer options for this binary's lesson: shaders from lesson().shader_dir (or
/// $PRTLAB_SHADER_DIR), validation from --validate.
RendererOptions renderer_options(bool validate);

}  // namespace prt::cli
