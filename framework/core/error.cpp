#include "core/error.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace prt {

static std::string join(const std::string& file, const std::string& field,
                        const std::string& what) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (!field.empty()) s += ": " + field;
  return s + ": " + what;
}

InputError::InputError(std::string file, std::string field, std::string what)
    : std::runtime_error(join(file, field, what)),
      file_(std::move(file)),
      field_(std::move(field)),
      reason_(std::move(what)) {}

NumericError::NumericError(std::string stage, std::string where)
    : std::runtime_error(stage + ": " + where) {}

void assert_fail(const char* expr, const char* file, int line, const char* msg) {
  std::fprintf(stderr, "prtlab: internal error at %s:%d: %s (%s)\n", file, line, msg, expr);
  std::fflush(stderr);
  if (const char* a = std::getenv("PRTLAB_ASSERT_ABORT"); a && std::strcmp(a, "1") == 0)
    std::abort();
  // _Exit, not exit: an invariant is broken, so no destructors or atexit handlers run on
  // state that may be inconsistent (and no other thread's half-written file is flushed).
  std::_Exit(exit_status::kInternal);
}

}  // namespace prt
