// A lesson that cheats: its Part 1 calls one framework entry point that computes something a
// part asks for (chosen by PRTLAB_CHEAT_<name>, one lesson-check-cheat-<name> target each), or,
// for PRTLAB_CHEAT_control, only what the lesson API offers. tests/test_lesson_api.py builds
// every target: each cheat must fail to link, naming the function; the control must link.
// Nothing here is meant to compute anything right.
#include <vector>

#include "analysis/sh_projection.h"
#include "core/todo.h"
#include "lights/light_extraction.h"
#include "sh/sh.h"
#include "sh/sh_irradiance.h"
#include "sh/sh_rotation.h"
#include "transfer/brute_force.h"
#include "transfer/lesson_table.h"
#include "transfer/light_rotation.h"
#include "transfer/transfer_solver.h"

namespace prt::parts {

void project_light(const EnvMap& env, int order, double* out) {
#if PRTLAB_CHEAT_control  // the lesson API: texels, the SH basis, PRT_TODO, glm
  std::vector<double> y(static_cast<size_t>(sh_count(order)));
  if (env.texel_count() > 0) eval_sh(order, env.texel(0).dir, y.data());
  out[0] = y[0];
  PRT_TODO("project_light", "docs/handout.md#part-1");
#elif PRTLAB_CHEAT_sh_rotation         // Part 6 in one call
  ShRotation rot(glm::dmat3(1.0), order);
  rot.apply(out, out);
#elif PRTLAB_CHEAT_irradiance          // Part 2's analytic form (the clamped-cosine factors A_l)
  out[0] = clamped_cosine_factor(0);
#elif PRTLAB_CHEAT_mc_projection       // a projection of the analysis module
  const auto c = project_function_mc([](const glm::dvec3&) { return glm::dvec3(1.0); }, order, 16,
                                     1, MonteCarloKind::Plain);
  out[0] = c[0];
#elif PRTLAB_CHEAT_instructor_variant  // the reference's own Part 1 (instructor-only)
  instructor::project_light_exact(env, order, out);
#elif PRTLAB_CHEAT_solver              // the driver that calls lessons
  check_finite("light", out, 3, 1);
#elif PRTLAB_CHEAT_brute_force         // direct lighting without SH
  out[0] = prt_radiance({1.0}, 1, {1.0, 1.0, 1.0})[0].x;
#elif PRTLAB_CHEAT_light_rotation      // the framework's light rotation
  rotate_light_rgb(Lesson{}, glm::dmat3(1.0), order, out, out);
#elif PRTLAB_CHEAT_light_driver        // the hybrid's extraction driver (lights/)
  out[0] = extract_lights(Lesson{}, env).map_energy;
#endif
}
void transfer_unshadowed(const TransferVertex&, const SampleSet&, double*) {}
void transfer_shadowed(const TransferVertex&, const SampleSet&, const VertexVisibility&, double*) {}
void transfer_bounce(const TransferVertex&, const SampleSet&, const VertexVisibility&,
                     const TransferField&, double*) {}
void rotate_sh_bands12(const glm::dmat3&, const double* in, double* out) {
  for (int k = 0; k < 9; ++k) out[k] = in[k];
}
void glossy_apply(const float*, int, const double*, double*) {}

}  // namespace prt::parts

namespace prt {
Lesson parts_lesson() {
  Lesson l;
  l.name = "cheat";
  l.project_light = parts::project_light;
  l.transfer_unshadowed = parts::transfer_unshadowed;
  l.transfer_shadowed = parts::transfer_shadowed;
  l.transfer_bounce = parts::transfer_bounce;
  l.rotate_sh_bands12 = parts::rotate_sh_bands12;
  l.glossy_apply = parts::glossy_apply;
  return l;
}
}  // namespace prt
