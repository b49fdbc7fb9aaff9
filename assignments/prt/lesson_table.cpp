// Placeholder lesson table until the lesson functions land.
//
// Student copy, generated from reference/prt/lesson_table.cpp by tools/make_assignments.py.
// Nothing to implement in this file.
#include "transfer/lesson.h"

namespace prt {
const Lesson& lesson() {
  static const Lesson table{"student", nullptr, nullptr, nullptr, nullptr, nullptr,
                            PRTLAB_LESSON_SHADER_DIR};
  return table;
}
}  // namespace prt
