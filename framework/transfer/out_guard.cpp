#include "transfer/out_guard.h"

#include <algorithm>
#include <bit>
#include <cstdint>

#include "transfer/lesson_guard.h"

namespace prt {
namespace {

// A NaN whose payload no arithmetic produces: any write, even `+=`, changes its bits, and the
// check compares bits.
constexpr uint64_t kGuardBits = 0x7ff4dead0000beefULL;

}  // namespace

GuardedOut::GuardedOut(size_t n) : n_(n), buf_(2 * n) { reset(); }

double* GuardedOut::reset() {
  std::fill(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(n_), 0.0);
  std::fill(buf_.begin() + static_cast<std::ptrdiff_t>(n_), buf_.end(),
            std::bit_cast<double>(kGuardBits));
  return buf_.data();
}

void GuardedOut::check(const std::string& part, const std::string& lesson, const std::string& where,
                       const std::string& layout) const {
  for (size_t i = n_; i < buf_.size(); ++i)
    if (std::bit_cast<uint64_t>(buf_[i]) != kGuardBits)
      throw LessonError(part + " (the " + lesson + " lesson's code) wrote past the end of out" +
                        where + ": out[" + std::to_string(i) + "] changed, and out has " +
                        std::to_string(n_) + " entries (" + layout + ")");
}

void keep_vertex_row(const GuardedOut& row, const char* part, const std::string& lesson, size_t v,
                     double* dst) {
  row.check(part, lesson, " at vertex " + std::to_string(v),
            "out[k] with k < samples.coeffs = " + std::to_string(row.size()));
  std::copy(row.cdata(), row.cdata() + row.size(), dst);
}

}  // namespace prt
