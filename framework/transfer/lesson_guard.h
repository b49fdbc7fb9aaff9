// prtlab/transfer/lesson_guard.h — a lesson whose parts say so when they throw.
//
// An exception that leaves a lesson's part is the lesson's (in a student build, the student's)
// code, not the framework's: a y.at(k) past the end, a std::vector of a negative size, a
// throw of one's own. Without a guard it reached cli/main.cpp as an anonymous std::exception
// and read "prtlab project: internal error: vector::_M_range_check: __n (which is 9) >= ...",
// a bug of prtlab by the exit-status table (core/error.h), naming no function. guard_parts
// wraps every part so that such an exception comes back as a LessonError naming the part, the
// lesson and the original exception's type and message; main prints it as the lesson's error.
#pragma once

#include <stdexcept>
#include <string>

#include "transfer/lesson_table.h"

namespace prt {

/// An exception that escaped a lesson's part, with the part's name: what() reads
/// "project_light (the student lesson's code) threw std::out_of_range: <its message>".
class LessonError : public std::runtime_error {
 public:
  LessonError(const std::string& part, const std::string& lesson, const std::string& type,
              const std::string& what);
  /// Any other mistake of the lesson's code the framework caught (a write past the end of an
  /// output array: transfer/light.cpp), the message naming the part first.
  explicit LessonError(const std::string& message) : std::runtime_error(message) {}
};

/// `lesson` with each provided part wrapped: an exception leaving the part becomes a
/// LessonError, except prt's own InputError and NumericError (they already name the input or
/// the stage) and a LessonError. Empty parts stay empty (require_part still names them).
Lesson guard_parts(Lesson lesson);

}  // namespace prt
