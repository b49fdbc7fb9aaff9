#include "core/todo.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>
#include <string>
#include <utility>

namespace prt {
namespace {
std::mutex g_mutex;
std::set<std::pair<std::string, int>>& sites() {
  static std::set<std::pair<std::string, int>> s;
  return s;
}
// Print paths relative to the repository: drop everything before "assignments/" or "reference/".
const char* short_path(const char* file) {
  for (const char* key : {"assignments/", "reference/", "framework/"})
    if (const char* p = std::strstr(file, key)) return p;
  return file;
}
}  // namespace

void todo_warning(const char* function, const char* file, int line, const char* doc) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!sites().insert({file, line}).second) return;
  std::fprintf(stderr, "prtlab: TODO not implemented: %s (%s:%d), see %s\n", function,
               short_path(file), line, doc);
  std::fflush(stderr);
  if (const char* fatal = std::getenv("PRTLAB_TODO_FATAL"); fatal && std::strcmp(fatal, "1") == 0)
    std::exit(4);
}

int todo_warning_count() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return static_cast<int>(sites().size());
}

}  // namespace prt
