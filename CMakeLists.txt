# prtlab: Precomputed Radiance Transfer teaching framework.
# One framework library (framework/), linked by the CLI, the viewer and the tests.
# Two lesson libraries implement the student API (framework/transfer/lesson.h):
#   assignments/ -> build/bin/prtlab      (what students edit)
#   reference/   -> build/bin/prtlab-ref  (the solution; absent in a student release)
cmake_minimum_required(VERSION 3.25)
project(prtlab LANGUAGES C CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "prtlab: in-source builds are not allowed; use `make` or `cmake --preset default`.")
endif()

include(cmake/prtlab_ccache.cmake)  # the compiler cache of the trusted builds

set(CMAKE_CXX_EXTENSIONS OFF)  # the standard itself is a target property (prtlab_options below)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(PRTLAB_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PRTLAB_WITH_RENDER "Build the Vulkan renderer and the viewer" ON)

# Build flags live on interface targets, not in global add_compile_options: every prtlab target
# links prtlab_options (through prtlab_core, the root of the framework), nothing else gets them.
#   prtlab_warnings  -Wall -Wextra; never -ffast-math: it makes std::isnan/std::isinf always
#                    false, and every stage checks for NaN.
#   prtlab_sanitize  ASan + UBSan when PRTLAB_SANITIZE (the build-asan preset).
add_library(prtlab_warnings INTERFACE)
target_compile_options(prtlab_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter -fno-fast-math)
add_library(prtlab_sanitize INTERFACE)
if(PRTLAB_SANITIZE)
  target_compile_options(prtlab_sanitize INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(prtlab_sanitize INTERFACE -fsanitize=address,undefined)
endif()
add_library(prtlab_options INTERFACE)
target_compile_features(prtlab_options INTERFACE cxx_std_20)
target_link_libraries(prtlab_options INTERFACE prtlab_warnings prtlab_sanitize)

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(tinyobjloader REQUIRED)
# Debian 12's Imath package config also lists its Python binding (Imath::PyImath_Python3_11, in
# python3-imath, which prtlab does not use) and prints a note that its file is missing. Harmless:
# the notes of this one find_package are hidden (a real failure is still an error).
set(CMAKE_MESSAGE_LOG_LEVEL NOTICE)
find_package(OpenEXR REQUIRED)
unset(CMAKE_MESSAGE_LOG_LEVEL)
find_package(embree 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

enable_testing()
include(GoogleTest)

# prtlab_add_test(NAME SOURCES... LIBS ...): one gtest executable per module, registered with ctest.
# Tests run from the source root so that they can find framework/tests/data and scenes.
# They are not part of `all` (a third of the build steps: `make demo` and the grader build none
# of them); the target prtlab_tests builds them all, and ctest builds it before it reads the
# test list (tools/ctest_build_tests.cmake.in), so `ctest --test-dir build` still just works.
function(prtlab_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} EXCLUDE_FROM_ALL ${T_SOURCES})
  # No compiler cache for the tests: the grader never builds them, and on a first build each
  # miss costs an extra preprocessor run (~5% of a compile; cmake/prtlab_ccache.cmake).
  set_target_properties(${name} PROPERTIES C_COMPILER_LAUNCHER "" CXX_COMPILER_LAUNCHER "")
  target_link_libraries(${name} PRIVATE ${T_LIBS} prtlab_options GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
  set_property(GLOBAL APPEND PROPERTY PRTLAB_TEST_TARGETS ${name})
endfunction()

# The committed .clang-format is the style: make test fails on a file it would change, once the
# tree has had its formatting commit (tools/format_enforced; until then, and where
# clang-format-14 is not installed, the test is skipped with the reason: tools/format.sh).
add_test(NAME Format.ClangFormat COMMAND ${PROJECT_SOURCE_DIR}/tools/format.sh --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Format.ClangFormat PROPERTIES SKIP_RETURN_CODE 77 LABELS format)

add_subdirectory(framework)
add_subdirectory(assignments)
# `cmake --install build --prefix DIR`: bin/prtlab[-ref] (prtlab_add_cli), the lesson shaders
# (prtlab_add_lesson) and the scenes; nothing installed refers back to the source tree, so the
# prefix may be moved (docs/cli.md#shaders; framework/cli/tests/test_install.py).
install(DIRECTORY assignments/scenes/ DESTINATION share/prtlab/scenes)
if(EXISTS ${PROJECT_SOURCE_DIR}/reference/CMakeLists.txt)
  add_subdirectory(reference)
endif()

# Every test executable (prtlab_add_test): `cmake --build build --target prtlab_tests`.
get_property(prtlab_test_targets GLOBAL PROPERTY PRTLAB_TEST_TARGETS)
add_custom_target(prtlab_tests)
add_dependencies(prtlab_tests ${prtlab_test_targets})
# ctest includes this script before the per-directory test lists (the gtest_discover_tests
# results), so the test binaries are built, or rebuilt, first. PRTLAB_CTEST_BUILD=0 skips it.
configure_file(${PROJECT_SOURCE_DIR}/tools/ctest_build_tests.cmake.in
               ${PROJECT_BINARY_DIR}/ctest_build_tests.cmake @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${PROJECT_BINARY_DIR}/ctest_build_tests.cmake)
