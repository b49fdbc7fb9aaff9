// prtlab/cli/envmap_arg.h — the ENVMAP argument of `prtlab project` and `prtlab extract-lights`.
//
// ENVMAP is an .exr (lat-long, or a cube cross: --layout latlong|cubemap-cross, default by the
// aspect ratio) or a scene .json, whose "envmap" is built as precompute builds it (the scene
// names its own layout, so --layout with a .json is a usage error). --clamp-invalid clamps
// negative / non-finite texels to 0 with a warning instead of refusing the file (envmap.h).
// The command's Args must accept "--layout" (a value) and "--clamp-invalid" (a switch).
#pragma once

#include <string>

#include "cli/command.h"
#include "envmap/envmap.h"

namespace prt::cli {

/// The environment map `path` names, with the command's --layout / --clamp-invalid. UsageError
/// for a bad --layout; InputError (naming the file) for a file that does not load.
EnvMap load_envmap_argument(const std::string& path, const Args& args);

}  // namespace prt::cli
