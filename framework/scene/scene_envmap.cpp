// The scene's light: an EXR file (lat-long or cross), six face files, or a procedural map.
#include "envmap/exr_io.h"
#include "envmap/procedural_envmap.h"
#include "scene/scene.h"

namespace prt {

EnvMap build_scene_envmap(const Scene& scene) {
  const EnvSpec& e = scene.envmap;
  EnvLoadOptions opts;
  opts.clamp_invalid = e.clamp_invalid;
  if (!e.file.empty()) return load_envmap(e.file, e.layout, opts);
  if (!e.faces.empty()) return load_cubemap_faces_exr(e.faces, opts);
  // Procedural maps are baked as cubemaps of resolution² texels per face; their parameter
  // errors name the scene file and "/envmap/params/<name>".
  return make_procedural_envmap(e.procedural, e.resolution, e.params, EnvLayout::Cubemap,
                                scene.path);
}

}  // namespace prt
