// lesson_table.cpp — the table through which the framework calls your functions.
//
// What it is for: framework/transfer/lesson.h declares `const Lesson& lesson()`; this file
// defines it with the functions of this folder. Nothing to change here.
// Handout: docs/handout.md (its first table lists the parts and their files)
#include "transfer/lesson.h"

namespace prt::reference {
void ref_project_light(const EnvMap& env, int order, double* out);
void ref_transfer_unshadowed(const TransferVertex& v, const SampleSet& samples, double* out);
void ref_transfer_shadowed(const TransferVertex& v, const SampleSet& samples,
                           const VertexVisibility& vis, double* out);
void ref_transfer_bounce(const TransferVertex& v, const SampleSet& samples,
                         const VertexVisibility& vis, const TransferField& prev, double* out);
void ref_rotate_sh_bands12(const glm::dmat3& R, const double* in, double* out);
void ref_glossy_apply(const float* M, int coeffs, const double* light_rgb, double* out);
}  // namespace prt::reference

namespace prt {

const Lesson& lesson() {
  namespace r = prt::reference;
  static const Lesson table{
      "reference",
      r::ref_project_light,
      r::ref_transfer_unshadowed,
      r::ref_transfer_shadowed,
      r::ref_transfer_bounce,
      r::ref_rotate_sh_bands12,
      PRTLAB_LESSON_SHADER_DIR,
      r::ref_glossy_apply,
  };
  return table;
}

}  // namespace prt
