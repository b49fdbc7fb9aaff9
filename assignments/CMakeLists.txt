# The student lesson: defines the parts of framework/transfer/lesson.h (namespace prt::parts).
# One source per part (docs/handout.md). prtlab_add_lesson generates the table the framework
# calls them through and checks that they call nothing but the lesson API.
# GENERATED from reference/CMakeLists.txt by tools/make_assignments.py — do not edit.
prtlab_add_lesson(prtlab_lesson_student
  NAME "student"
  SHADERS ${CMAKE_CURRENT_SOURCE_DIR}/shaders
  SOURCES
    prt/light_projection.cpp
    prt/diffuse_transfer.cpp
    prt/interreflection.cpp
    prt/sh_rotation.cpp
    prt/glossy_transfer.cpp
    prt/light_extraction.cpp
)
prtlab_add_cli(prtlab prtlab_lesson_student "student")

