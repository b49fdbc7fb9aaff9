// prtlab/cli/envmap_arg.cpp — see envmap_arg.h.
#include "cli/envmap_arg.h"

#include "envmap/exr_io.h"
#include "scene/scene.h"

namespace prt::cli {

EnvMap load_envmap_argument(const std::string& path, const Args& args) {
  const std::string layout = args.get("--layout", "auto");
  if (layout != "auto" && layout != "latlong" && layout != "cubemap-cross")
    throw UsageError{"--layout must be latlong or cubemap-cross, got '" + layout + "'"};
  const bool clamp = args.has("--clamp-invalid");
  if (path.ends_with(".json")) {
    if (args.has("--layout"))
      throw UsageError{"--layout applies to an .exr; a scene names its layout in \"envmap\""};
    Scene scene = load_scene(path);
    if (clamp) scene.envmap.clamp_invalid = true;
    return build_scene_envmap(scene);
  }
  EnvLoadOptions opts;
  opts.clamp_invalid = clamp;
  return load_envmap(path, layout, opts);
}

}  // namespace prt::cli
