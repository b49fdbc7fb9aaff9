// The scene's geometry: every object loaded or generated, moved into world space, flattened.
#include <cmath>

#include "core/error.h"
#include "core/limits.h"
#include "mesh/mesh.h"
#include "mesh/procedural_mesh.h"
#include "scene/scene.h"
#include "scene/transform.h"

namespace prt {

Mesh build_object_mesh(const Scene& scene, size_t i, std::vector<std::string>* warnings) {
  PRT_ASSERT(i < scene.objects.size(), "object index out of range");
  const SceneObject& obj = scene.objects[i];
  Mesh m;
  if (!obj.mesh.empty()) {
    m = load_mesh(obj.mesh, warnings);
  } else {
    // make_primitive splits "<file>: <pointer>" back into InputError(file, pointer/params/…).
    const std::string pointer = obj.pointer.empty() ? "/objects/" + std::to_string(i) : obj.pointer;
    m = make_primitive(obj.primitive, obj.params,
                       (scene.path.empty() ? std::string("<scene>") : scene.path) + ": " + pointer);
  }
  transform_mesh(m, obj.transform);
  // Each coordinate within ±1e16 (core/limits.h) after the move: a far translate or a large
  // scale is the scene's doing, so the scene's transform is named, not the mesh file.
  for (size_t v = 0; v < m.positions.size(); ++v)
    for (int c = 0; c < 3; ++c)
      if (!(std::fabs(m.positions[v][c]) <= kMaxCoordinateMagnitude))
        throw InputError(
            scene.path.empty() ? "<scene>" : scene.path,
            (obj.pointer.empty() ? "/objects/" + std::to_string(i) : obj.pointer) + "/transform",
            "moves vertex " + std::to_string(v) + " of " +
                (obj.mesh.empty() ? "primitive " + obj.primitive : obj.mesh) + " to coordinate " +
                format_limit(m.positions[v][c]) + ", beyond ±" +
                format_limit(kMaxCoordinateMagnitude) + " (core/limits.h)");
  PRT_ASSERT(obj.material >= 0 && static_cast<size_t>(obj.material) < scene.materials.size(),
             "object material index out of range");
  m.vertex_material.assign(m.positions.size(), static_cast<uint32_t>(obj.material));
  return m;
}

std::vector<double> vertex_albedo(const Scene& scene, const Mesh& mesh) {
  std::vector<double> albedo(mesh.vertex_count());
  for (size_t v = 0; v < albedo.size(); ++v) {
    const uint32_t m = v < mesh.vertex_material.size() ? mesh.vertex_material[v] : 0;
    PRT_ASSERT(m < scene.materials.size(), "vertex material index in range");
    albedo[v] = scene.materials[m].albedo;
  }
  return albedo;
}

void append_object_mesh(const Scene& scene, size_t i, const Mesh& m, Mesh& all) {
  const uint64_t total = all.positions.size() + m.positions.size();
  if (total > limit_value(Limit::MeshVertices))
    throw InputError(scene.path, scene.objects[i].pointer,
                     "the scene reaches " + std::to_string(total) + " vertices with this object; " +
                         limit_note(Limit::MeshVertices));
  all.append(m);
}

Mesh build_scene_mesh(const Scene& scene, std::vector<std::string>* warnings) {
  Mesh all;
  all.source = scene.path.empty() ? "scene" : scene.path;
  // The scene's total against Limit::MeshVertices (core/limits.h), which is also far below
  // the 2^32 − 1 vertices a uint32 index buffer addresses.
  for (size_t i = 0; i < scene.objects.size(); ++i)
    append_object_mesh(scene, i, build_object_mesh(scene, i, warnings), all);
  all.source = scene.path.empty() ? "scene" : scene.path;
  validate_mesh(all);
  return all;
}

}  // namespace prt
