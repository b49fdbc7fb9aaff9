#include "transfer/light.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "sh/sh.h"
#include "transfer/lesson_guard.h"

namespace prt {

namespace {

// The guard after the lesson's out array: a NaN whose payload no arithmetic produces (any write,
// even `+=`, changes its bits), compared bit for bit after the call.
constexpr uint64_t kGuardBits = 0x7ff4dead0000beefULL;

}  // namespace

std::vector<double> compute_light(const Lesson& lesson, const EnvMap& env, int order) {
  require_part(lesson, lesson.project_light, "project_light");
  const size_t nc = static_cast<size_t>(sh_count(order));
  // 3·nc entries for the lesson, then as many guard entries: a loop one band or one k too far
  // (k <= coeffs, a wrong sh_count) writes into them instead of into the heap, and is named.
  std::vector<double> out(6 * nc, std::bit_cast<double>(kGuardBits));
  std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(3 * nc), 0.0);
  lesson.project_light(env, order, out.data());
  for (size_t i = 3 * nc; i < out.size(); ++i)
    if (std::bit_cast<uint64_t>(out[i]) != kGuardBits)
      throw LessonError(
          "project_light (the " + lesson.name + " lesson's code) wrote past the end of out: out[" +
          std::to_string(i) + "] changed, and out has " + std::to_string(3 * nc) +
          " entries (out[k*3 + c] with k < (order+1)² = " + std::to_string(nc) + ", c < 3)");
  out.resize(3 * nc);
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
