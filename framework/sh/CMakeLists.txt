# SH math: the basis, rotation, irradiance (clamped-cosine convolution) and ringing windows.
add_library(prtlab_sh STATIC
  sh.cpp
  sh_rotation.cpp
  sh_irradiance.cpp
  sh_window.cpp
)
target_link_libraries(prtlab_sh PUBLIC prtlab_core)

prtlab_add_test(test_sh
  SOURCES tests/sh_test.cpp tests/sh_rotation_test.cpp tests/sh_irradiance_test.cpp
          tests/sh_window_test.cpp
  LIBS prtlab_sh)
