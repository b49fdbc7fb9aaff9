# Scene files: JSON → typed structs (scene.h), object transforms, and the scene's mesh/envmap.
add_library(prtlab_scene STATIC
  scene.cpp
  json_reader.cpp
  scene_json.cpp
  transform.cpp
  scene_build.cpp
  scene_envmap.cpp
)
target_link_libraries(prtlab_scene PUBLIC prtlab_core prtlab_sh prtlab_mesh prtlab_envmap
                      nlohmann_json::nlohmann_json glm::glm)

prtlab_add_test(test_scene
  SOURCES tests/scene_test.cpp
  LIBS prtlab_scene)
