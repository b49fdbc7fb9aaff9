// prtlab/transfer/light_rotation.h — turning the SH light with the environment.
//
// The environment turns by R: L'(ω) = L(R⁻¹ω) (sh/sh_rotation.h's convention, R = Rz·Ry·Rx for
// the scene's "light_rotation_deg", docs/conventions.md). Each band l rotates on its own by its
// (2l+1)×(2l+1) matrix D_l(R); band 0 is unchanged. Bands 1 and 2 go through the lesson's Part 6
// (rotate_sh_bands12, one call per colour channel), every higher band through the framework's
// ShRotation (Ivanic–Ruedenberg recurrences, sh/sh_rotation.h). So wherever the light is turned
// — `rotate-light`, `render --light-rotation`, the viewer — a student sees their own Part 6.
#pragma once

#include <string>

#include <glm/mat3x3.hpp>

#include "transfer/lesson_table.h"

namespace prt {

/// in, out: [(order+1)², 3] row-major RGB coefficients (may alias). Bands 1–2 by
/// lesson.rotate_sh_bands12 (its outputs checked: NumericError("rotate_sh_bands12", "channel C,
/// coefficient K is not finite")), the others by ShRotation. A lesson without the part (an
/// empty member) gets every band from ShRotation. Returns who rotated bands 1–2: "lesson
/// (<name>)" or "framework".
std::string rotate_light_rgb(const Lesson& lesson, const glm::dmat3& R, int order, const double* in,
                             double* out);

}  // namespace prt
