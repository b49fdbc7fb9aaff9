// Placeholder lesson table until the lesson functions land.
#include "transfer/lesson.h"

namespace prt {
const Lesson& lesson() {
  static const Lesson table{"reference", nullptr, nullptr, nullptr, nullptr, nullptr,
                            PRTLAB_LESSON_SHADER_DIR};
  return table;
}
}  // namespace prt
