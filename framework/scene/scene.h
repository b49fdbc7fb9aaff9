// prtlab/scene/scene.h — a JSON scene file parsed once into typed structs.
//
// Schema (docs/scenes.md is the full reference; every key below is optional unless marked):
// {
//   "name": "sphere_on_plane",                   // default: the file name without .json
//   "description": "free text",
//   "envmap": {                                  // required; exactly one of file / faces /
//   procedural
//     "file": "envmaps/studio.exr",              // path relative to the scene file
//     "layout": "latlong" | "cubemap-cross",     // how "file" is laid out (default latlong)
//     "faces": ["px.exr","nx.exr","py.exr","ny.exr","pz.exr","nz.exr"],  // six face files
//     "procedural": "constant" | "sky" | "studio" | "colored-faces",
//     "resolution": 64,                          // procedural only: cube-face size, 1..4096
//     "params": { ... },                         // procedural parameters
//     (envmap/procedural_envmap.h) "clamp_invalid": false                     // replace
//     NaN/Inf/negative texels by 0, warning
//   },
//   "materials": { "white": { "type": "diffuse", "albedo": 0.8 } },   // albedo in [0, 1)
//                                                // or { "type": "glossy", "albedo": 0.5,
//                                                //      "exponent": 16 } (docs/glossy.md)
//                                                // no "material" → "default" (albedo 0.8)
//   "objects": [                                 // required, at least one
//     { "name": "bunny", "mesh": "meshes/bunny.glb", "material": "white",
//       "transform": { "translate": [0,0,0], "rotate_deg": [0,0,0], "scale": 1 } },
//                                                // M = T·R·S, R = Rz·Ry·Rx (scene/transform.h)
//     { "primitive": "sphere", "params": { "radius": 1 }, "material": "white" }
//   ],
//   "prt": { "order": 2, "modes": ["unshadowed","shadowed","interreflected"],
//            "samples": 1024, "bounces": 2, "seed": 1,
//            "glossy_precision": "float32" | "float16",     // glossy matrices (docs/glossy.md)
//            "lights": "auto" | 0..4, "light_threshold": 0.05 },  // the hybrid (docs/hybrid.md)
//   "camera": { "eye": [0,1,4], "target": [0,0,0], "up": [0,1,0], "fov_deg": 40,
//               "width": 512, "height": 512 },
//   "render": { "exposure": 0.0, "light_rotation_deg": [0,0,0] }
// }
// Unknown keys are errors. Every error is InputError(scene file, JSON pointer, what), e.g.
//   scenes/demo.json: /prt/modes/1: unknown transfer mode "shadowd" (expected unshadowed, …)
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json_fwd.hpp>

#include "envmap/envmap.h"
#include "mesh/mesh.h"

namespace prt {

enum class TransferMode { Unshadowed, Shadowed, Interreflected };
const char* to_string(TransferMode m);       ///< "unshadowed", "shadowed", "interreflected"
bool mode_needs_visibility(TransferMode m);  ///< shadowed and interreflected

struct EnvSpec {
  std::string file;                ///< resolved path (absolute or relative to cwd), or ""
  std::string layout = "latlong";  ///< for file: "latlong" or "cubemap-cross"
  std::vector<std::string> faces;  ///< six resolved paths, or empty
  std::string procedural;          ///< procedural name, or ""
  int resolution = 64;
  std::map<std::string, double> params;  ///< procedural parameters, numbers only
  bool clamp_invalid = false;
};

struct Material {
  std::string name;
  std::string type = "diffuse";
  double albedo = 0.8;  ///< scalar reflectance ρ in [0, 1); the transfer vector contains ρ/π
  /// "glossy" only: the Phong exponent s in [0, 1e5] (albedo is then ρ_s; glossy/phong_lobe.h).
  double exponent = 16;
};

struct SceneObject {
  std::string name;                      ///< "name" key, else "object<i>" (for messages)
  std::string mesh;                      ///< resolved mesh path, or ""
  std::string primitive;                 ///< procedural mesh name, or ""
  std::map<std::string, double> params;  ///< primitive parameters
  int material = 0;                      ///< index into Scene::materials
  glm::dmat4 transform{1.0};             ///< object → world, scene/transform.h
  std::string pointer;                   ///< JSON pointer of the object ("/objects/3")
};

/// How the glossy transfer matrices are stored (docs/glossy.md#float16): float32, or IEEE
/// binary16 at half the size (relative rounding ≤ 2⁻¹¹ per entry; core/half.h).
enum class GlossyPrecision { F32, F16 };

struct PrtSettings {
  int order = 2;  ///< max SH degree N: (N+1)² coefficients
  std::vector<TransferMode> modes{TransferMode::Unshadowed};
  int samples = 1024;  ///< sphere samples per vertex (a perfect square is stratified exactly)
  int bounces = 1;     ///< interreflection bounces on top of the shadowed pass
  uint64_t seed = 1;
  /// "glossy_precision": the dtype of DIR/transfer_glossy_<mode>.npy (and of the GPU buffer);
  /// ignored by scenes without glossy materials; not part of the diffuse cache key.
  GlossyPrecision glossy_precision = GlossyPrecision::F32;
  /// "lights": the hybrid's shadow-mapped lights cut out of the envmap (lights/light_extraction.h,
  /// docs/hybrid.md): -1 = "auto" (those with ≥ light_threshold of the map's energy, at most 4),
  /// 0 = none (plain PRT), 1..4 = that many. Not part of the transfer cache key.
  int lights = -1;
  double light_threshold = 0.05;  ///< "light_threshold" in (0, 1]: auto's energy fraction
};

struct Camera {
  glm::dvec3 eye{0, 1, 4}, target{0, 0, 0}, up{0, 1, 0};
  double fov_deg = 40;
  int width = 512, height = 512;
};

struct RenderSettings {
  double exposure = 0.0;               ///< stops: pixel = radiance · 2^exposure before tone map
  glm::dvec3 light_rotation_deg{0.0};  ///< XYZ Euler angles applied to the environment
};

struct Scene {
  std::string path;  ///< the scene file ("" when built in code)
  std::string name;
  EnvSpec envmap;
  std::vector<Material> materials;
  std::vector<SceneObject> objects;
  PrtSettings prt;
  Camera camera;
  RenderSettings render;

  bool needs_visibility() const;  ///< any mode that shoots rays
  bool has_mode(TransferMode m) const;
};

/// Parse and validate. Relative paths are resolved against the scene file's directory.
/// A file that is not JSON: InputError(path, "line L, column C", …) from the parser's position;
/// nesting deeper than kMaxJsonDepth is refused before parsing, a number that overflows a
/// double (1e400) names its JSON pointer (core/json_parse.h). Only a regular file is read.
Scene load_scene(const std::string& path);
/// The same checks on an already parsed document; base_dir "" leaves relative paths as given
/// (relative to the cwd). Referenced files must exist.
Scene parse_scene(const nlohmann::json& j, const std::string& path_for_errors,
                  const std::string& base_dir);

/// The mode names accepted in "prt.modes" and on the command line, in canonical order.
const std::vector<std::string>& transfer_mode_names();
/// "unshadowed" → Unshadowed …; false if the name is unknown.
bool parse_transfer_mode(const std::string& name, TransferMode* out);

/// Object i in world space: loaded (mesh/mesh.h load_mesh) or generated (mesh/procedural_mesh.h
/// make_primitive, errors naming "/objects/i/params/…"), transformed (scene/transform.h),
/// vertex_material = the object's material index. Mesh warnings go to *warnings when given.
Mesh build_object_mesh(const Scene& scene, size_t i, std::vector<std::string>* warnings = nullptr);
/// All objects flattened into one world-space mesh (vertex_material set), validated; vertices
/// in object order, so vertex v of the result is stable for a given scene file.
Mesh build_scene_mesh(const Scene& scene, std::vector<std::string>* warnings = nullptr);
/// all += m (object i's mesh), after checking the scene's total against Limit::MeshVertices
/// (InputError naming the object): what build_scene_mesh does per object, for a caller that
/// builds the objects itself (info), so that it stops at the limit as precompute does.
void append_object_mesh(const Scene& scene, size_t i, const Mesh& m, Mesh& all);
/// The scene's environment map, loaded or generated.
EnvMap build_scene_envmap(const Scene& scene);
/// ρ of each vertex of build_scene_mesh(scene) (its material's albedo): what the transfer is
/// computed with, and what a DIR's "albedo" key is checked against (prtdir/prt_dir.h).
std::vector<double> vertex_albedo(const Scene& scene, const Mesh& mesh);

}  // namespace prt
