# Mesh IO (glTF, OBJ), validation, area-weighted normals and procedural shapes.
add_library(prtlab_mesh STATIC
  mesh.cpp
  gltf_accessor.cpp
  gltf_uri.cpp
  gltf_loader.cpp
  obj_loader.cpp
  procedural_mesh.cpp
)
target_link_libraries(prtlab_mesh
  PUBLIC prtlab_core glm::glm
  PRIVATE TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json)

prtlab_add_test(test_mesh
  SOURCES tests/mesh_test.cpp tests/gltf_loader_test.cpp tests/obj_loader_test.cpp
          tests/procedural_mesh_test.cpp tests/mesh_assets_test.cpp tests/mesh_bad_input_test.cpp
          tests/obj_bad_input_test.cpp
  LIBS prtlab_mesh nlohmann_json::nlohmann_json)
