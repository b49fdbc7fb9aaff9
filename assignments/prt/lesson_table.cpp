// lesson_table.cpp — the table through which the framework calls your functions.
//
// What it is for: framework/transfer/lesson.h declares `const Lesson& lesson()`; this file
// defines it with the functions of this folder. Nothing to change here.
// Handout: docs/handout.md (its first table lists the parts and their files)
//
// Student copy, generated from reference/prt/lesson_table.cpp by tools/make_assignments.py.
// Nothing to implement in this file.
#include "transfer/lesson.h"

namespace prt::parts {
void project_light(const EnvMap& env, int order, double* out);
void transfer_unshadowed(const TransferVertex& v, const SampleSet& samples, double* out);
void transfer_shadowed(const TransferVertex& v, const SampleSet& samples,
                       const VertexVisibility& vis, double* out);
void transfer_bounce(const TransferVertex& v, const SampleSet& samples,
                     const VertexVisibility& vis, const TransferField& prev, double* out);
void rotate_sh_bands12(const glm::dmat3& R, const double* in, double* out);
void glossy_apply(const float* M, int coeffs, const double* light_rgb, double* out);
}  // namespace prt::parts

namespace prt {

const Lesson& lesson() {
  namespace r = prt::parts;
  static const Lesson table{
      "student",
      r::project_light,
      r::transfer_unshadowed,
      r::transfer_shadowed,
      r::transfer_bounce,
      r::rotate_sh_bands12,
      PRTLAB_LESSON_SHADER_DIR,
      r::glossy_apply,
  };
  return table;
}

}  // namespace prt
