# The reference lesson: implements framework/transfer/lesson.h.
add_library(prtlab_lesson_reference STATIC
  prt/lesson_table.cpp
)
target_link_libraries(prtlab_lesson_reference PUBLIC prtlab::framework)
target_compile_definitions(prtlab_lesson_reference PRIVATE
  PRTLAB_LESSON_SHADER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/shaders")
prtlab_add_cli(prtlab-ref prtlab_lesson_reference)
