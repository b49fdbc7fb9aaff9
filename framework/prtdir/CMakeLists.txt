# The precompute directory as one generation (prt_dir.h): what precompute publishes and what
# render, view and info accept. Between the writer (framework/precompute) and the readers
# (framework/render, the CLI) — the one contract of the arrays on disk.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of each file, as Python's hashlib has it
add_library(prtlab_prtdir STATIC
  generation_read.cpp
  prt_dir.cpp
)
target_link_libraries(prtlab_prtdir PUBLIC prtlab_core prtlab_mesh prtlab_envmap_texels prtlab_scene
                      nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto)

prtlab_add_test(test_prtdir
  SOURCES tests/prt_dir_test.cpp
  LIBS prtlab_prtdir)
