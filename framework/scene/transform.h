// prtlab/scene/transform.h — object → world transforms of scene objects.
//
// Conventions (fixed here; docs/scenes.md repeats them for users):
//   * Angles are in degrees, right-handed: a positive angle turns counter-clockwise when looking
//     down the axis towards the origin (+Y up, as in glTF).
//   * "rotate_deg": [x, y, z] are XYZ Euler angles applied in that order to the object:
//     first about X, then about Y, then about Z, all about the fixed world axes, so
//         R = Rz(z) · Ry(y) · Rx(x)
//     (the same matrix as glm::eulerAngleZYX(z, y, x)).
//   * The full transform is M = T · R · S: scale first, then rotate, then translate.
//   * Points transform by M; normals by the inverse transpose of M's upper 3×3 and are
//     renormalised (a non-uniform scale would otherwise tilt and shrink them).
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "mesh/mesh.h"

namespace prt {

/// Rx(x), Ry(y), Rz(z) composed as R = Rz · Ry · Rx; angles in degrees. The same matrix as
/// sh/sh_rotation.h rotation_from_euler_xyz_deg (the light's rotation), which computes it.
glm::dmat3 rotation_xyz_deg(const glm::dvec3& deg);

/// M = T(translate) · R(rotate_deg) · S(scale). scale components must be non-zero.
glm::dmat4 make_transform(const glm::dvec3& translate, const glm::dvec3& rotate_deg,
                          const glm::dvec3& scale);

/// Applies M to mesh in place: positions by M, normals by (M₃ₓ₃⁻¹)ᵀ then renormalised.
/// Precondition: M's 3×3 part is invertible (the scene parser rejects zero scales).
void transform_mesh(Mesh& mesh, const glm::dmat4& M);

}  // namespace prt
