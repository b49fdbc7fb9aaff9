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
)
target_include_directories(prtlab_core PUBLIC ${PROJECT_SOURCE_DIR}/framework)
target_link_libraries(prtlab_core PUBLIC prtlab_options Threads::Threads glm::glm nlohmann_json::nlohmann_json)

# prtlab_embed_files(OUT FUNCTION FILES ...): generates the C++ source OUT defining
# prt::FUNCTION(), the files as core/embedded_file.h's EmbeddedFile list (names relative to the
# source root), regenerated when a file changes. Add OUT to a target's sources.
set(PRTLAB_EMBED_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/embed_files.cmake CACHE INTERNAL "")
function(prtlab_embed_files out fn)
  cmake_parse_arguments(E "" "" "FILES" ${ARGN})
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DFUNCTION=${fn} -DROOT=${PROJECT_SOURCE_DIR}
            "-DFILES=${E_FILES}" -P ${PRTLAB_EMBED_SCRIPT}
    DEPENDS ${E_FILES} ${PRTLAB_EMBED_SCRIPT}
    COMMENT "Embedding ${fn}()"
    VERBATIM)
endfunction()

prtlab_add_test(test_core
  SOURCES tests/npy_test.cpp tests/half_test.cpp tests/parallel_test.cpp tests/content_hash_test.cpp
          tests/file_io_test.cpp tests/json_parse_test.cpp tests/limits_test.cpp
          tests/progress_test.cpp
  LIBS prtlab_core)
