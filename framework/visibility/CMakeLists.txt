# Shadow and hit rays through Embree 3 (visibility.h).
add_library(prtlab_visibility STATIC
  visibility.cpp
)
target_link_libraries(prtlab_visibility PUBLIC prtlab_core prtlab_mesh PRIVATE embree)

prtlab_add_test(test_visibility
  SOURCES tests/visibility_test.cpp
  LIBS prtlab_visibility)
