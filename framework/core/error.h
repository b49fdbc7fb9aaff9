// prtlab/core/error.h — the one error type for bad input.
//
// Every loader and validator throws InputError with three parts, so that a user reads
//   "scenes/box.json: /objects/0/material/albedo: must be in [0, 1), got 1.2"
// and knows the file, the field (a JSON pointer, an EXR channel, a glTF accessor, ...) and what
// was wrong. The CLI catches it, prints what() and exits with status 2 (bad input).
// Internal invariants use PRT_ASSERT (programming errors, exit 3), never InputError.
#pragma once

#include <stdexcept>
#include <string>

namespace prt {

class InputError : public std::runtime_error {
 public:
  /// file: the path as the user gave it; field: where inside the file ("" if the whole file);
  /// what: what is wrong, with the offending value where there is one.
  InputError(std::string file, std::string field, std::string what);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, field_, reason_;
};

/// A numerical check failed inside a stage (a NaN or Inf produced, not read): names the stage
/// and where ("transfer_shadowed: vertex 1234, coefficient 5 is NaN").
class NumericError : public std::runtime_error {
 public:
  NumericError(std::string stage, std::string where);
};

[[noreturn]] void assert_fail(const char* expr, const char* file, int line, const char* msg);

}  // namespace prt

#define PRT_ASSERT(cond, msg) \
  ((cond) ? (void)0 : ::prt::assert_fail(#cond, __FILE__, __LINE__, (msg)))
