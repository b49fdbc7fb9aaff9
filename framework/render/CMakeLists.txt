# The Vulkan renderer (headless): RAII wrappers, run-time GLSL compilation, the mesh and sky
# passes, and HeadlessRenderer (renderer.h, the only header the CLI needs).
# QUIET: FindVulkan always looks for the glslc tool and would report "missing components:
# glslc"; prtlab compiles GLSL with glslang at run time and never needs it.
find_package(Vulkan REQUIRED QUIET)
find_package(glslang REQUIRED)  # needs Threads, found by the top-level CMakeLists

add_library(prtlab_render STATIC
  vk_check.cpp
  vk_context.cpp
  vk_resources.cpp
  gpu_wait.cpp
  gpu_watchdog.cpp
  vk_pipeline.cpp
  shader_compiler.cpp
  shader_library.cpp
  camera.cpp
  prt_arrays.cpp
  mesh_pass.cpp
  sky_pass.cpp
  shadow_frame.cpp
  shadow_pass.cpp
  renderer.cpp
)
target_link_libraries(prtlab_render
  PUBLIC prtlab_core prtlab_sh prtlab_envmap prtlab_image prtlab_mesh prtlab_scene prtlab_prtdir prtlab_lights prtlab_glossy Vulkan::Vulkan
  PRIVATE prtlab_precompute glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits)
# `VkFooCreateInfo ci{VK_STRUCTURE_TYPE_...}` (sType set, the rest zero) is the Vulkan idiom.
target_compile_options(prtlab_render PRIVATE -Wno-missing-field-initializers)
# The framework's GLSL, embedded (shader_library.h): this module's passes and what other modules
# add to the global property PRTLAB_FRAMEWORK_SHADERS (glossy/CMakeLists.txt).
set_property(GLOBAL APPEND PROPERTY PRTLAB_FRAMEWORK_SHADERS
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh_common.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh_inputs.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh_prt.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh_lambert.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh_difference.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh_glossy.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh_hybrid.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh_lights.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh_surface.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_mesh_hybrid.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/prt_shadow.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/shadow_depth.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/shadow_coords.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/shadow_classify.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/sky.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/sky.frag)
get_property(framework_shaders GLOBAL PROPERTY PRTLAB_FRAMEWORK_SHADERS)
prtlab_embed_files(${CMAKE_CURRENT_BINARY_DIR}/framework_shaders.cpp framework_shaders
                   FILES ${framework_shaders})
target_sources(prtlab_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/framework_shaders.cpp)

prtlab_add_test(test_render
  SOURCES tests/shader_compiler_test.cpp tests/render_test.cpp
  LIBS prtlab_render)
target_compile_options(test_render PRIVATE -Wno-missing-field-initializers)

# The hybrid's shadow maps against the CPU hybrid (analysis/hybrid_reference.h, ray-traced).
prtlab_add_test(test_render_shadow
  SOURCES tests/shadow_test.cpp
  LIBS prtlab_render prtlab_analysis prtlab_lights)

# What render reads from DIR, one generation of it while a writer publishes (no GPU).
prtlab_add_test(test_render_arrays
  SOURCES tests/render_arrays_test.cpp
  LIBS prtlab_render prtlab_glossy)
