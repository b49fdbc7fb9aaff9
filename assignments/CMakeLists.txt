# The student lesson: implements framework/transfer/lesson.h.
# One source per part (docs/handout.md); lesson_table.cpp wires them into lesson().
# GENERATED from reference/CMakeLists.txt by tools/make_assignments.py — do not edit.
add_library(prtlab_lesson_student STATIC
  prt/lesson_table.cpp
  prt/light_projection.cpp
  prt/diffuse_transfer.cpp
  prt/interreflection.cpp
  prt/sh_rotation.cpp
  prt/glossy_transfer.cpp
)
target_link_libraries(prtlab_lesson_student PUBLIC prtlab::framework)
target_compile_definitions(prtlab_lesson_student PRIVATE
  PRTLAB_LESSON_SHADER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/shaders")
prtlab_add_cli(prtlab prtlab_lesson_student)

