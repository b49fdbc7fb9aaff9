// prtlab — command-line entry point shared by `prtlab` (student lesson) and `prtlab-ref`.
// Compiled into each executable with its lesson library (prtlab_add_cli); the lesson is the
// value parts_lesson() returns, each part guarded (transfer/lesson_guard.h: an exception that
// leaves it names the part), handed to every command (cli/command.h, Context).
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/error.h"
#include "transfer/lesson_guard.h"
#include "transfer/lesson_table.h"

namespace {

void print_help(const char* argv0, const prt::Lesson& lesson) {
  std::printf("usage: %s <command> [options]   (lesson: %s)\n\ncommands:\n", argv0,
              lesson.name.c_str());
  for (const auto& c : prt::cli::all_commands()) std::printf("  %-12s %s\n", c.name, c.summary);
  std::printf("\nRun '%s <command> --help' for a command's options.\n", argv0);
}

}  // namespace

int main(int argc, char** argv) {
  const prt::Lesson lesson = prt::guard_parts(prt::parts_lesson());
  const prt::cli::Context ctx{lesson};
  const char* argv0 = "prtlab";
  if (argc > 0) {
    const char* slash = std::strrchr(argv[0], '/');
    argv0 = slash ? slash + 1 : argv[0];
  }
  if (argc < 2) {
    print_help(argv0, lesson);
    return 2;
  }
  std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_help(argv0, lesson);
    return 0;
  }
  for (const auto& c : prt::cli::all_commands()) {
    if (name != c.name) continue;
    std::vector<std::string> args(argv + 2, argv + argc);
    for (const auto& a : args)
      if (a == "--help" || a == "-h") {
        std::printf("usage: %s\n\n%s\n\n%s\n", c.usage, c.summary, c.help);
        return 0;
      }
    // One exit status per kind of failure (core/error.h, docs/cli.md#exit-status).
    namespace xs = prt::exit_status;
    try {
      return c.run(ctx, args);
    } catch (const prt::cli::UsageError& e) {
      std::fprintf(stderr, "%s %s: %s\nusage: %s\n", argv0, c.name, e.message.c_str(), c.usage);
      return xs::kBadInput;
    } catch (const prt::InputError& e) {
      std::fprintf(stderr, "%s %s: error: %s\n", argv0, c.name, e.what());
      return xs::kBadInput;
    } catch (const prt::NumericError& e) {
      std::fprintf(stderr, "%s %s: numerical error: %s\n", argv0, c.name, e.what());
      return xs::kNonFinite;
    } catch (const prt::LessonError& e) {
      // the lesson's code threw (exit 3 as before, but named: not a bug of the framework)
      std::fprintf(stderr, "%s %s: error in the lesson's code: %s\n", argv0, c.name, e.what());
      return xs::kInternal;
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "%s %s: internal error: out of memory (std::bad_alloc)\n", argv0,
                   c.name);
      return xs::kInternal;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s %s: internal error: %s\n", argv0, c.name, e.what());
      return xs::kInternal;
    } catch (...) {
      std::fprintf(stderr, "%s %s: internal error: unknown exception\n", argv0, c.name);
      return xs::kInternal;
    }
  }
  std::fprintf(stderr, "%s: unknown command '%s'\n", argv0, name.c_str());
  print_help(argv0, lesson);
  return 2;
}
