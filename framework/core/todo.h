// prtlab/core/todo.h — darts-style "put your code here" for student stubs.
//
// PRT_TODO("project_light", "docs/handout.md#part-1") prints, once per call site and process,
//   prtlab: TODO not implemented: project_light (assignments/prt/light_projection.cpp:42), see
//   docs/handout.md#part-1
// and returns, so that the program keeps running on a placeholder result (zeros).
// With PRTLAB_TODO_FATAL=1 in the environment (the autograder sets it for some checks) the
// first TODO reached exits with status 4 instead.
//
// A result computed through a TODO can outlive the process (precompute's cache): the driver
// keeps the warnings of such a result with it (todo_messages) and, when it serves the result
// again, repeats them (todo_replay), so a stub's cached output never appears silently.
#pragma once

#include <string>
#include <vector>

namespace prt {
void todo_warning(const char* function, const char* file, int line, const char* doc);
/// How many distinct TODO sites have warned in this process (tests use it).
int todo_warning_count();
/// The warnings printed so far, in order, without the "prtlab: " prefix and newline.
std::vector<std::string> todo_messages();
/// A mark in the sequence of TODO hits (every call of todo_warning counts, printed or not).
unsigned long long todo_mark();
/// The warning of every site hit after `mark` (each once, in the order first printed): what a
/// stage that ran since then went through, even when the warning itself was printed earlier.
std::vector<std::string> todo_messages_since(unsigned long long mark);
/// Prints "prtlab: <message> (result from the cache)" once per message and process; counts as
/// a warning (todo_warning_count) and is fatal like one under PRTLAB_TODO_FATAL=1.
void todo_replay(const std::string& message);
}  // namespace prt

#define PRT_TODO(function, doc) ::prt::todo_warning((function), __FILE__, __LINE__, (doc))
