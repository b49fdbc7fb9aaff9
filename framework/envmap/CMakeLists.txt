# prtlab_envmap: cube-face convention, exact texel weights, the EnvMap container, EXR input
# and output with validation, layout conversion and procedural maps.
add_library(prtlab_envmap STATIC
  cube_faces.cpp
  texel_weights.cpp
  envmap.cpp
  exr_io.cpp
  envmap_convert.cpp
  procedural_envmap.cpp
  sh_basis_envmap.cpp
)
target_link_libraries(prtlab_envmap PUBLIC prtlab_core prtlab_image prtlab_sh)

prtlab_add_test(test_envmap
  SOURCES tests/cube_faces_test.cpp tests/texel_weights_test.cpp tests/envmap_test.cpp
          tests/exr_io_test.cpp tests/envmap_convert_test.cpp tests/procedural_envmap_test.cpp
  LIBS prtlab_envmap OpenEXR::OpenEXR)
