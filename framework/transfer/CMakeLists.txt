# Per-vertex transfer: the student's contract (lesson.h), the lesson as a value (lesson_table.h),
# the solver that calls it over a mesh, the light stage, the content-keyed cache and the
# brute-force reference path used by the tests. The precompute driver is framework/precompute/.

# The lesson API: all a lesson library may link (lesson.h's header comment lists it).
add_library(prtlab_lesson_types STATIC
  transfer_field.cpp
)
target_link_libraries(prtlab_lesson_types PUBLIC prtlab_core prtlab_envmap_texels)
add_library(prtlab_lesson_api INTERFACE)
add_library(prtlab::lesson_api ALIAS prtlab_lesson_api)
target_link_libraries(prtlab_lesson_api INTERFACE
  prtlab_core prtlab_sh_basis prtlab_envmap_texels prtlab_lights_lesson prtlab_lesson_types
  glm::glm)

add_library(prtlab_transfer STATIC
  light.cpp
  light_rotation.cpp
  transfer_solver.cpp
  vertex_order.cpp
  hit_store.cpp
  brute_force.cpp
  cache.cpp
  lesson_guard.cpp
  out_guard.cpp
)
target_link_libraries(prtlab_transfer PUBLIC
  prtlab_lesson_api prtlab_core prtlab_sh prtlab_sampling prtlab_envmap prtlab_mesh prtlab_scene
  prtlab_visibility nlohmann_json::nlohmann_json)
target_compile_definitions(prtlab_transfer PRIVATE PRTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# prtlab_add_lesson(LIB NAME <name> SOURCES ... SHADERS <dir> [INSTRUCTOR])
# A lesson library: the given part sources plus a table generated from lesson_table.cpp.in
# (parts_lesson(), designated initialisers naming this library's prt::parts functions) and the
# GLSL of SHADERS embedded as it is at build time (lesson_builtin_shaders(): the fallback of a
# binary copied out of its tree), in a block that the precompute cache's keys leave out. The renderer reads the lesson's GLSL at run time from
# <bin>/../share/prtlab/shaders/<name> (render/shader_library.h): in the build tree a link to
# SHADERS made here, so a save there hot-reloads; `cmake --install` copies the files there.
# It links the lesson API only, and lesson-check-<name> links every object of it alone against
# that API, so a part that calls e.g. the framework's SH rotation fails the build, with
# lesson_link_check.sh naming what it called. INSTRUCTOR: the library also defines the
# instructor-only variants of transfer/lesson_table.h (the reference does).
set(PRTLAB_LESSON_TEMPLATE_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
function(prtlab_add_lesson lib)
  cmake_parse_arguments(L "INSTRUCTOR" "NAME;SHADERS" "SOURCES" ${ARGN})
  set(PRTLAB_LESSON_NAME ${L_NAME})
  set(PRTLAB_LESSON_SHADER_DIR ${L_SHADERS})
  set(PRTLAB_LESSON_INSTRUCTOR ${L_INSTRUCTOR})
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/${lib})
  configure_file(${PRTLAB_LESSON_TEMPLATE_DIR}/lesson_table.cpp.in ${gen}/lesson_table.cpp @ONLY)
  configure_file(${PRTLAB_LESSON_TEMPLATE_DIR}/lesson_check_main.cpp.in ${gen}/lesson_check_main.cpp
                 @ONLY)
  # The lesson's GLSL is the two files of the shader contract (render/shader_library.h), named
  # rather than globbed: a CONFIGURE_DEPENDS glob makes every `ninja -n` stop at "Re-checking
  # globbed directories" (2 steps), so the grader's and the release's build-step counts read 2.
  set(shaders)
  foreach(f prt_diffuse.glsl prt_glossy.glsl)
    if(EXISTS ${L_SHADERS}/${f})
      list(APPEND shaders ${L_SHADERS}/${f})
    endif()
  endforeach()
  # One fixed-size block in its own section, left out of the executable's identity
  # (core/executable_identity.h), so a shader-only edit keeps the precompute cache.
  prtlab_embed_files(${gen}/lesson_shaders.cpp lesson_builtin_shaders FILES ${shaders}
                     BLOCK_SIZE ${PRTLAB_LESSON_GLSL_BLOCK_SIZE}
                     SECTION ${PRTLAB_LESSON_GLSL_SECTION})
  # No debug info for it (a debug build's would hold a copy of the text, outside the block).
  set_source_files_properties(${gen}/lesson_shaders.cpp PROPERTIES COMPILE_OPTIONS -g0)
  set(share ${CMAKE_BINARY_DIR}/share/prtlab/shaders)
  file(MAKE_DIRECTORY ${share})
  file(CREATE_LINK ${L_SHADERS} ${share}/${L_NAME} SYMBOLIC)
  install(FILES ${shaders} DESTINATION share/prtlab/shaders/${L_NAME})
  add_library(${lib} STATIC ${L_SOURCES} ${gen}/lesson_table.cpp ${gen}/lesson_shaders.cpp)
  target_link_libraries(${lib} PUBLIC prtlab::lesson_api)
  target_include_directories(${lib} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set(check lesson-check-${L_NAME})
  add_executable(${check} ${gen}/lesson_check_main.cpp)
  target_link_libraries(${check} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${lib}>" prtlab::lesson_api)
  set_target_properties(${check} PROPERTIES
    CXX_LINKER_LAUNCHER "${PRTLAB_LESSON_TEMPLATE_DIR}/lesson_link_check.sh;${L_NAME}"
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lesson-check)
endfunction()

prtlab_add_test(test_transfer
  SOURCES tests/transfer_test.cpp tests/vertex_order_test.cpp
  LIBS prtlab_transfer)

# The lesson API's boundary, tested: lessons that call framework functions which compute a part
# (tests/cheat_lesson.cpp, one target each, never built by default) must fail to link with the
# message naming the call; the control lesson, which only uses the API, must link
# (tests/test_lesson_api.py builds them).
foreach(cheat control sh_rotation irradiance mc_projection instructor_variant solver
        brute_force light_rotation light_driver)
  add_library(lesson_cheat_${cheat} STATIC EXCLUDE_FROM_ALL tests/cheat_lesson.cpp)
  target_compile_definitions(lesson_cheat_${cheat} PRIVATE PRTLAB_CHEAT_${cheat}=1)
  target_link_libraries(lesson_cheat_${cheat} PUBLIC prtlab::lesson_api)
  configure_file(lesson_check_main.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/cheat_main.cpp @ONLY)
  add_executable(lesson-check-cheat-${cheat} EXCLUDE_FROM_ALL
                 ${CMAKE_CURRENT_BINARY_DIR}/cheat_main.cpp)
  target_link_libraries(lesson-check-cheat-${cheat} PRIVATE
    "$<LINK_LIBRARY:WHOLE_ARCHIVE,lesson_cheat_${cheat}>" prtlab::lesson_api)
  set_target_properties(lesson-check-cheat-${cheat} PROPERTIES
    CXX_LINKER_LAUNCHER "${CMAKE_CURRENT_SOURCE_DIR}/lesson_link_check.sh;cheat-${cheat}")
endforeach()
