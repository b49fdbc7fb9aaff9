# The precompute driver: light, per-vertex transfer through the lesson (lesson.h), the cache,
# meta.json, and the brute-force reference path used by the tests.
add_library(prtlab_transfer STATIC
  transfer_field.cpp
  light.cpp
  transfer_solver.cpp
  brute_force.cpp
  cache.cpp
  precompute.cpp
)
target_link_libraries(prtlab_transfer PUBLIC
  prtlab_core prtlab_sh prtlab_sampling prtlab_envmap prtlab_mesh prtlab_scene prtlab_visibility
  nlohmann_json::nlohmann_json)
target_compile_definitions(prtlab_transfer PRIVATE PRTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Driver tests with a fake lesson defined in the test (no dependency on reference/).
prtlab_add_test(test_transfer
  SOURCES tests/precompute_test.cpp
  LIBS prtlab_transfer)
