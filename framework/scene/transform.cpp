#include "scene/transform.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace prt {

namespace {
constexpr double kPi = 3.14159265358979323846;
double radians(double deg) { return deg * (kPi / 180.0); }
}  // namespace

glm::dmat3 rotation_xyz_deg(const glm::dvec3& deg) {
  const double cx = std::cos(radians(deg.x)), sx = std::sin(radians(deg.x));
  const double cy = std::cos(radians(deg.y)), sy = std::sin(radians(deg.y));
  const double cz = std::cos(radians(deg.z)), sz = std::sin(radians(deg.z));
  // glm is column-major: m[c][r]. Written out as rows for readability, then transposed.
  const glm::dmat3 rx = glm::transpose(glm::dmat3(1, 0, 0,  //
                                                  0, cx, -sx,  //
                                                  0, sx, cx));
  const glm::dmat3 ry = glm::transpose(glm::dmat3(cy, 0, sy,  //
                                                  0, 1, 0,  //
                                                  -sy, 0, cy));
  const glm::dmat3 rz = glm::transpose(glm::dmat3(cz, -sz, 0,  //
                                                  sz, cz, 0,  //
                                                  0, 0, 1));
  return rz * ry * rx;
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
