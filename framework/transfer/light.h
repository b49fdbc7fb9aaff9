// prtlab/transfer/light.h — the light stage: the envmap projected onto SH by the lesson.
//
// L[k][c] = Σ_texels L_c(ω_t) · Y_k(ω_t) · ΔΩ_t  (lesson.h, Part 1), (order+1)² × 3 row-major,
// linear RGB radiance coefficients. The lesson accumulates in double (anchored fact: float32
// sums of millions of HDR texels drift by ~5e-3); the driver checks every output.
#pragma once

#include <vector>

#include "envmap/envmap.h"
#include "transfer/lesson_table.h"

namespace prt {

/// lesson.project_light into a zeroed array, then NumericError("light", "coefficient K,
/// channel C is NaN|Inf (written by the lesson's project_light)") on the first non-finite
/// value: the stage name alone did not tell a student which of their functions it was.
/// A write past the end of the (order+1)²·3 entries (a loop one k or one band too far) lands
/// in a guard instead of the heap and throws LessonError naming the entry.
std::vector<double> compute_light(const Lesson& lesson, const EnvMap& env, int order);

}  // namespace prt
