# The hybrid's light extraction (light_extraction.h): the brightest compact lights of an envmap
# as directional lights, and the residual map PRT keeps. The lesson's Part 7 finds and cuts each
# light; this module drives it (count, threshold, where to look next) and shades the lights.
# cone_texels.h is the helper Part 7 may call: part of the lesson API (transfer/CMakeLists.txt).
add_library(prtlab_lights_lesson STATIC
  cone_texels.cpp
)
target_link_libraries(prtlab_lights_lesson PUBLIC prtlab_envmap_texels prtlab_core glm::glm)

add_library(prtlab_lights STATIC
  light_extraction.cpp
)
target_link_libraries(prtlab_lights PUBLIC prtlab_lesson_api prtlab_envmap_texels prtlab_core)

# The framework's side only (the helper, the driver with fake lessons, the shading): the method
# itself is tested on the reference lesson (reference/prt/tests/light_extraction_test.cpp).
prtlab_add_test(test_lights
  SOURCES tests/light_extraction_test.cpp
  LIBS prtlab_lights prtlab_envmap)
