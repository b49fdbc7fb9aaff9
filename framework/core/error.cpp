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

/// s with every run of more than 512 characters without a space cut to its first 64 (at a UTF-8
/// character boundary) and its length: a scene key, name or path of a million characters was
/// echoed whole, twice (in the JSON pointer and in the message). Real paths stay whole.
static std::string shorten_runs(std::string s) {
  constexpr size_t kLongRun = 512, kKept = 64;
  std::string out;
  size_t at = 0;
  while (at < s.size()) {
    const size_t b = s.find_first_not_of(' ', at);
    out.append(s, at, (b == std::string::npos ? s.size() : b) - at);
    if (b == std::string::npos) break;
    size_t e = s.find(' ', b);
    if (e == std::string::npos) e = s.size();
    if (e - b <= kLongRun) {
      out.append(s, b, e - b);
    } else {
      size_t keep = kKept;
      while (keep > 0 && (static_cast<unsigned char>(s[b + keep]) & 0xC0) == 0x80) --keep;
      out.append(s, b, keep).append("… (" + std::to_string(e - b) + " characters)");
    }
    at = e;
  }
  return out;
}

InputError::InputError(std::string file, std::string field, std::string what)
    : std::runtime_error(join(file, shorten_runs(field), shorten_runs(what))),
      file_(std::move(file)),
      field_(shorten_runs(std::move(field))),
      reason_(shorten_runs(std::move(what))) {}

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
