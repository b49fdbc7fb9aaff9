// Placeholder lesson table until the lesson functions land.
#include "transfer/lesson.h"

namespace prt {
const Lesson& lesson() {
  static const Lesson table{"student", nullptr, nullptr, nullptr, nullptr, nullptr,
                            PRTLAB_LESSON_SHADER_DIR};
  return table;
}
}  // namespace prt
