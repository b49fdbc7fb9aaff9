# The reference lesson: implements framework/transfer/lesson.h.
# One source per part (docs/handout.md); lesson_table.cpp wires them into lesson().
add_library(prtlab_lesson_reference STATIC
  prt/lesson_table.cpp
  prt/light_projection.cpp
  prt/diffuse_transfer.cpp
  prt/interreflection.cpp
  prt/sh_rotation.cpp
  prt/glossy_transfer.cpp
)
target_link_libraries(prtlab_lesson_reference PUBLIC prtlab::framework)
target_compile_definitions(prtlab_lesson_reference PRIVATE
  PRTLAB_LESSON_SHADER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/shaders")
prtlab_add_cli(prtlab-ref prtlab_lesson_reference)

# BEGIN SOLUTION
# The reference solution's own tests: analytic and brute-force checks of every part.
prtlab_add_test(test_reference
  SOURCES
    prt/tests/light_projection_test.cpp
    prt/tests/diffuse_transfer_test.cpp
    prt/tests/interreflection_test.cpp
    prt/tests/radiance_test.cpp
    prt/tests/sh_rotation_test.cpp
    prt/tests/glossy_transfer_test.cpp
  LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,prtlab_lesson_reference>" prtlab::framework)
# END SOLUTION
