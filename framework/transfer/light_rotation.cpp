#include "transfer/light_rotation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.h"
#include "sh/sh.h"
#include "sh/sh_rotation.h"
#include "transfer/out_guard.h"

namespace prt {
namespace {

/// Band 0 does not rotate (D_0 = 1), so the framework keeps in[0] whatever the lesson wrote;
/// a lesson that changed it (left it 0, negated it, put it through a matrix) misread the part
/// even where its bands 1-2 are right, so it is told, once a process. The stub's all-zero
/// placeholder has its own TODO warning and gets none.
void warn_if_band0_changed(const double* in9, const double* out9) {
  static std::atomic<bool> warned{false};
  if (std::all_of(out9, out9 + 9, [](double x) { return x == 0.0; })) return;
  if (std::fabs(out9[0] - in9[0]) <= 1e-12 * std::max(1.0, std::fabs(in9[0]))) return;
  if (warned.exchange(true)) return;
  std::fprintf(stderr,
               "prtlab: warning: rotate_sh_bands12 wrote out[0] = %.17g for in[0] = %.17g: band 0 "
               "does not rotate, out[0] = in[0] (docs/handout.md#part-6); the framework keeps "
               "in[0]\n",
               out9[0], in9[0]);
}

}  // namespace

std::string rotate_light_rgb(const Lesson& lesson, const glm::dmat3& R, int order, const double* in,
                             double* out) {
  PRT_ASSERT(order >= 0, "rotate_light_rgb: order >= 0");
  const size_t rows = static_cast<size_t>(sh_count(order));
  const std::vector<double> src(in, in + rows * 3);  // in and out may alias
  ShRotation(R, order).apply_rgb(src.data(), out);
  if (!lesson.rotate_sh_bands12 || order < 1) return "framework";
  const size_t k12 = std::min<size_t>(rows, 9);  // an order-1 light has only band 1
  GuardedOut rotated(9);  // a write past out[8] is named, not a smashed stack (out_guard.h)
  for (size_t c = 0; c < 3; ++c) {
    double in9[9] = {0};
    double* out9 = rotated.reset();
    for (size_t k = 0; k < k12; ++k) in9[k] = src[k * 3 + c];
    lesson.rotate_sh_bands12(R, in9, out9);
    rotated.check("rotate_sh_bands12", lesson.name, "",
                  "out[k] with k < 9: bands 0-2, out[l*l + l + m]");
    warn_if_band0_changed(in9, out9);
    for (size_t k = 1; k < k12; ++k) {
      if (!std::isfinite(out9[k]))
        throw NumericError("rotate_sh_bands12", "channel " + std::to_string(c) + ", coefficient " +
                                                    std::to_string(k) + " is not finite");
      out[k * 3 + c] = out9[k];
    }
  }
  return "lesson (" + lesson.name + ")";
}

}  // namespace prt
