// prtlab/core/todo.h — darts-style "put your code here" for student stubs.
//
// PRT_TODO("project_light", "docs/handout.md#part-1") prints, once per call site and process,
//   prtlab: TODO not implemented: project_light (assignments/prt/light_projection.cpp:42), see docs/handout.md#part-1
// and returns, so that the program keeps running on a placeholder result (zeros).
// With PRTLAB_TODO_FATAL=1 in the environment (the autograder sets it for some checks) the
// first TODO reached exits with status 4 instead.
#pragma once

namespace prt {
void todo_warning(const char* function, const char* file, int line, const char* doc);
/// How many distinct TODO sites have warned in this process (tests use it).
int todo_warning_count();
}  // namespace prt

#define PRT_TODO(function, doc) ::prt::todo_warning((function), __FILE__, __LINE__, (doc))
