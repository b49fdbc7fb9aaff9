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

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(PRTLAB_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PRTLAB_WITH_RENDER "Build the Vulkan renderer and the viewer" ON)

# Never -ffast-math: it makes std::isnan/std::isinf always false, and every stage checks for NaN.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -fno-fast-math)
if(PRTLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(embree 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

enable_testing()
include(GoogleTest)

# prtlab_add_test(NAME SOURCES... LIBS ...): one gtest executable per module, registered with ctest.
# Tests run from the source root so that they can find framework/tests/data and scenes.
function(prtlab_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

add_subdirectory(framework)
add_subdirectory(assignments)
if(EXISTS ${PROJECT_SOURCE_DIR}/reference/CMakeLists.txt)
  add_subdirectory(reference)
endif()
