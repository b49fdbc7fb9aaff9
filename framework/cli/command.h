// prtlab/cli/command.h — one subcommand of the `prtlab` CLI.
//
// Each subcommand lives in its own file (cmd_<name>.cpp) and exposes a `Command` through a
// function declared in commands.h; commands.cpp lists them in one table, in --help order.
// Exit codes (core/error.h prt::exit_status, docs/cli.md#exit-status): 0 ok, 1 a check failed
// (e.g. `info` found an invalid file), 2 bad arguments or bad input (usage line / InputError
// printed), 3 internal error (incl. a failed PRT_ASSERT), 4 a TODO under PRTLAB_TODO_FATAL=1,
// 5 a stage produced NaN/Inf (NumericError).
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "transfer/lesson_table.h"

namespace prt::cli {

/// What every command gets besides its arguments: the lesson this executable runs (main's
/// parts_lesson(); transfer/lesson_table.h). Commands pass it on explicitly.
struct Context {
  const Lesson& lesson;
};

struct Command {
  const char* name;
  const char* summary;  ///< one line for `prtlab --help`
  const char* usage;    ///< "prtlab info PATH", printed with the help and on bad arguments
  const char* help;     ///< the long help: options and what is written
  int (*run)(const Context& ctx, const std::vector<std::string>& args);  ///< args after the name
};

/// Thrown by commands for bad arguments; main prints "prtlab <cmd>: <msg>" and the usage line.
struct UsageError {
  std::string message;
};

/// Tiny argument parser shared by the commands: positional arguments plus --flag VALUE and
/// --switch options. Unknown options and missing values are UsageErrors.
class Args {
 public:
  /// value_options take one argument; switches take none.
  Args(const std::vector<std::string>& args, const std::vector<std::string>& value_options,
       const std::vector<std::string>& switches);
  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& opt) const;
  std::string get(const std::string& opt, const std::string& fallback = "") const;
  /// Parse as an integer in [lo, hi]; UsageError naming the option otherwise.
  long get_int(const std::string& opt, long fallback, long lo, long hi) const;
  double get_double(const std::string& opt, double fallback) const;
  /// Parse "X,Y,Z" as three finite numbers (e.g. Euler angles in degrees); UsageError naming
  /// the option otherwise.
  glm::dvec3 get_vec3(const std::string& opt, const glm::dvec3& fallback) const;
  /// get_vec3 for XYZ Euler angles in degrees: each within ±360, as the scene's rotate_deg
  /// (docs/scenes.md); UsageError naming the option and the angle otherwise.
  glm::dvec3 get_angles_deg(const std::string& opt, const glm::dvec3& fallback) const;
  /// Exactly n positional arguments, else UsageError("expected …").
  void expect_positional(size_t n, const char* what) const;

 private:
  std::vector<std::string> positional_;
  std::vector<std::pair<std::string, std::string>> values_;
  std::vector<std::string> switches_;
};

}  // namespace prt::cli
