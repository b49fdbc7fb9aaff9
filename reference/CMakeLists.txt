# The reference lesson: defines the parts of framework/transfer/lesson.h (namespace prt::parts).
# One source per part (docs/handout.md). prtlab_add_lesson generates the table the framework
# calls them through and checks that they call nothing but the lesson API.
prtlab_add_lesson(prtlab_lesson_reference
  NAME "reference"
  SHADERS ${CMAKE_CURRENT_SOURCE_DIR}/shaders
  SOURCES
    prt/light_projection.cpp
    prt/diffuse_transfer.cpp
    prt/interreflection.cpp
    prt/sh_rotation.cpp
    prt/glossy_transfer.cpp
    prt/light_extraction.cpp
    # BEGIN SOLUTION
    # Instructor-only Part 1 variants for the report (transfer/lesson_table.h).
    instructor/light_precision.cpp
  INSTRUCTOR
    # END SOLUTION
)
prtlab_add_cli(prtlab-ref prtlab_lesson_reference "reference")

# BEGIN SOLUTION
# The reference solution's own tests: analytic and brute-force checks of every part, and the
# stiff and extreme cases of the transfer pipeline run on the reference lesson.
prtlab_add_test(test_reference
  SOURCES
    prt/tests/light_projection_test.cpp
    prt/tests/diffuse_transfer_test.cpp
    prt/tests/interreflection_test.cpp
    prt/tests/radiance_test.cpp
    prt/tests/sh_rotation_test.cpp
    prt/tests/glossy_transfer_test.cpp
    prt/tests/light_precision_test.cpp
    prt/tests/transfer_stability_test.cpp
    prt/tests/hybrid_test.cpp
    prt/tests/light_extraction_test.cpp
  LIBS prtlab_lesson_reference prtlab::framework)
# END SOLUTION
