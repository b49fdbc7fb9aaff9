# prtlab_envmap: cube-face convention, exact texel weights, the EnvMap container.
add_library(prtlab_envmap STATIC
  cube_faces.cpp
  texel_weights.cpp
  envmap.cpp
)
target_link_libraries(prtlab_envmap PUBLIC prtlab_core)

prtlab_add_test(test_envmap
  SOURCES tests/cube_faces_test.cpp tests/texel_weights_test.cpp
  LIBS prtlab_envmap)
