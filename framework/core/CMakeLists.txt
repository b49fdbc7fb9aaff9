add_library(prtlab_core STATIC
  error.cpp
  json_parse.cpp
  limits.cpp
  file_io.cpp
  half.cpp
  npy.cpp
  npy_read.cpp
  parallel.cpp
  progress.cpp
  content_hash.cpp
  todo.cpp
  executable_path.cpp
  executable_identity.cpp
  embedded_file.cpp
)
target_include_directories(prtlab_core PUBLIC ${PROJECT_SOURCE_DIR}/framework)
target_link_libraries(prtlab_core PUBLIC prtlab_options Threads::Threads glm::glm nlohmann_json::nlohmann_json)

# prtlab_embed_files(OUT FUNCTION FILES ... [BLOCK_SIZE N SECTION S]): generates the C++ source
# OUT defining prt::FUNCTION(), the files as core/embedded_file.h's EmbeddedFile list (names
# relative to the source root), regenerated when a file changes. Add OUT to a target's sources.
# BLOCK_SIZE/SECTION: the files in one zero-padded char[N] placed in ELF section S (the lesson's
# GLSL: core/executable_identity.h); files that do not fit are a build error.
set(PRTLAB_EMBED_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/embed_files.cmake CACHE INTERNAL "")
# Where a lesson's GLSL goes (prtlab_add_lesson): core/executable_identity.h spells the same
# (kLessonGlslSection, kLessonGlslBlockSize; ExecutableIdentity tests check they agree).
set(PRTLAB_LESSON_GLSL_SECTION .prtlab_lesson_glsl CACHE INTERNAL "")
set(PRTLAB_LESSON_GLSL_BLOCK_SIZE 65536 CACHE INTERNAL "")
function(prtlab_embed_files out fn)
  cmake_parse_arguments(E "" "BLOCK_SIZE;SECTION" "FILES" ${ARGN})
  set(block)
  if(E_BLOCK_SIZE)
    set(block -DBLOCK_SIZE=${E_BLOCK_SIZE} -DSECTION=${E_SECTION})
  endif()
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DFUNCTION=${fn} -DROOT=${PROJECT_SOURCE_DIR}
            "-DFILES=${E_FILES}" ${block} -P ${PRTLAB_EMBED_SCRIPT}
    DEPENDS ${E_FILES} ${PRTLAB_EMBED_SCRIPT}
    COMMENT "Embedding ${fn}()"
    VERBATIM)
endfunction()

prtlab_add_test(test_core
  SOURCES tests/npy_test.cpp tests/half_test.cpp tests/parallel_test.cpp tests/content_hash_test.cpp
          tests/file_io_test.cpp tests/json_parse_test.cpp tests/limits_test.cpp
          tests/progress_test.cpp
  LIBS prtlab_core)

# The identity probes (tests/identity_probe.cpp): three executables linked like prtlab, a and b
# differing only in their embedded GLSL, a and c only in code. The GLSL library's generated
# source has the same name in each (<dir>/lesson_shaders.cpp), as a rebuild of prtlab has, and
# no debug info, which would record the differing directory names. ASan's metadata records them
# too: under PRTLAB_SANITIZE the tests that compare probes skip, saying so.
foreach(v a b c)
  set(glsl ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/identity_probe/${v}/prt_diffuse.glsl)
  if(v STREQUAL "c")
    set(glsl ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/identity_probe/a/prt_diffuse.glsl)
  endif()
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/identity_probe_${v}/lesson_shaders.cpp)
  prtlab_embed_files(${gen} lesson_builtin_shaders FILES ${glsl}
                     BLOCK_SIZE ${PRTLAB_LESSON_GLSL_BLOCK_SIZE} SECTION ${PRTLAB_LESSON_GLSL_SECTION})
  add_library(identity_probe_glsl_${v} STATIC EXCLUDE_FROM_ALL ${gen})
  target_link_libraries(identity_probe_glsl_${v} PUBLIC prtlab_core)
  add_executable(identity_probe_${v} EXCLUDE_FROM_ALL tests/identity_probe.cpp)
  target_link_libraries(identity_probe_${v} PRIVATE identity_probe_glsl_${v} prtlab_core)
  foreach(t identity_probe_glsl_${v} identity_probe_${v})
    target_compile_options(${t} PRIVATE -g0)
    set_target_properties(${t} PROPERTIES C_COMPILER_LAUNCHER "" CXX_COMPILER_LAUNCHER ""
                          RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/identity_probe)
  endforeach()
endforeach()
target_compile_definitions(identity_probe_c PRIVATE PRTLAB_PROBE_CODE=2)
target_sources(test_core PRIVATE tests/executable_identity_test.cpp tests/embedded_file_test.cpp)
add_dependencies(test_core identity_probe_a identity_probe_b identity_probe_c)
target_compile_definitions(test_core PRIVATE
  PRTLAB_IDENTITY_PROBE_A="$<TARGET_FILE:identity_probe_a>"
  PRTLAB_IDENTITY_PROBE_B="$<TARGET_FILE:identity_probe_b>"
  PRTLAB_IDENTITY_PROBE_C="$<TARGET_FILE:identity_probe_c>"
  PRTLAB_IDENTITY_PROBE_SANITIZED=$<BOOL:${PRTLAB_SANITIZE}>)

# A lesson's GLSL larger than its block stops the build, saying so.
add_test(NAME EmbedFiles.BlockTooSmallIsABuildError
         COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/too_small.cpp -DFUNCTION=f
                 -DROOT=${PROJECT_SOURCE_DIR}
                 -DFILES=${CMAKE_CURRENT_SOURCE_DIR}/tests/data/identity_probe/b/prt_diffuse.glsl
                 -DBLOCK_SIZE=64 -DSECTION=.s -P ${PRTLAB_EMBED_SCRIPT})
set_tests_properties(EmbedFiles.BlockTooSmallIsABuildError PROPERTIES
  # CMake wraps a message's lines where the path makes them long: any run of spaces and newlines.
  PASS_REGULAR_EXPRESSION
  "take[ \n]+[0-9]+[ \n]+bytes[ \n]+embedded,[ \n]+more[ \n]+than[ \n]+the[ \n]+64[ \n]+the[ \n]+binary[ \n]+reserves"
  LABELS test_core)
