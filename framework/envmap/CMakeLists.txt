# HDR environment maps, in two libraries:
#   prtlab_envmap_texels  the EnvMap container: texels with their centre direction and exact solid
#                         angle, the cube-face convention — part of the lesson API
#                         (transfer/lesson.h: Part 1 sums over env.texel(i));
#   prtlab_envmap         EXR IO, layout conversion, procedural and SH-basis maps.
add_library(prtlab_envmap_texels STATIC
  cube_faces.cpp
  texel_weights.cpp
  envmap.cpp
)
target_link_libraries(prtlab_envmap_texels PUBLIC prtlab_core)

add_library(prtlab_envmap STATIC
  exr_io.cpp
  envmap_convert.cpp
  procedural_envmap.cpp
  sh_basis_envmap.cpp
)
target_link_libraries(prtlab_envmap PUBLIC prtlab_envmap_texels prtlab_core prtlab_image prtlab_sh_basis)

prtlab_add_test(test_envmap
  SOURCES tests/cube_faces_test.cpp tests/texel_weights_test.cpp tests/envmap_test.cpp
          tests/exr_io_test.cpp tests/exr_bad_input_test.cpp tests/envmap_convert_test.cpp
          tests/procedural_envmap_test.cpp tests/exr_multipart_test.cpp
  LIBS prtlab_envmap OpenEXR::OpenEXR)
