#include "transfer/light.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "sh/sh.h"
#include "transfer/out_guard.h"

namespace prt {

std::vector<double> compute_light(const Lesson& lesson, const EnvMap& env, int order) {
  require_part(lesson, lesson.project_light, "project_light");
  const size_t nc = static_cast<size_t>(sh_count(order));
  // A loop one k or one band too far writes into the guard, not the heap (transfer/out_guard.h).
  GuardedOut guarded(3 * nc);
  lesson.project_light(env, order, guarded.data());
  guarded.check("project_light", lesson.name, "",
                "out[k*3 + c] with k < (order+1)² = " + std::to_string(nc) + ", c < 3");
  std::vector<double> out(guarded.data(), guarded.data() + 3 * nc);
  static const char* kChannel[3] = {"R", "G", "B"};
  for (size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      throw NumericError("light", "coefficient " + std::to_string(i / 3) + ", channel " +
                                      kChannel[i % 3] + " is " +
                                      (std::isnan(out[i]) ? "NaN" : "Inf") +
                                      " (written by the lesson's project_light)");
  return out;
}

}  // namespace prt
