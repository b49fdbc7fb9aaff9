#include "scene/transform.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "sh/sh_rotation.h"

namespace prt {

glm::dmat3 rotation_xyz_deg(const glm::dvec3& deg) {
  // One implementation for objects and the light (docs/conventions.md): sh/sh_rotation.h.
  return rotation_from_euler_xyz_deg(deg);
}

glm::dmat4 make_transform(const glm::dvec3& translate, const glm::dvec3& rotate_deg,
                          const glm::dvec3& scale) {
  const glm::dmat3 r = rotation_xyz_deg(rotate_deg);
  glm::dmat4 m(1.0);
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) m[c][row] = r[c][row] * scale[c];  // R · S: scale column c
  m[3] = glm::dvec4(translate, 1.0);
  return m;
}

void transform_mesh(Mesh& mesh, const glm::dmat4& M) {
  const glm::dmat3 linear(M);
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
  for (auto& p : mesh.positions) p = glm::vec3(M * glm::dvec4(glm::dvec3(p), 1.0));
  for (auto& n : mesh.normals) {
    glm::dvec3 t = normal_matrix * glm::dvec3(n);
    const double len = glm::length(t);
    // A unit input normal cannot map to zero through an invertible matrix; keep it finite anyway.
    n = len > 0 ? glm::vec3(t / len) : glm::vec3(0, 1, 0);
  }
}

}  // namespace prt
