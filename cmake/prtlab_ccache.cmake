# The compiler cache of the trusted builds (this build/, the grader's slot template and
# reference), included by the top-level CMakeLists.txt and by the small project of
# autograder/tests/test_warm_template.py. ccache, when installed, with a cache per repository
# (PRTLAB_CCACHE_DIR, default .cache/ccache) and the paths under PRTLAB_CCACHE_BASEDIR rewritten
# relative to the build directory: the grader's template (sources in slot-<i>/tree, built in
# slot-<i>/tree/build, the same relative paths) reuses what `make build` compiled
# (autograder/src/prtgrade/workspace.py). The student's compile under the grader runs with
# CCACHE_DISABLE=1 and does not see the cache (workspace.ninja). A launcher given on the command
# line or in the environment (CMAKE_CXX_COMPILER_LAUNCHER) wins; -DPRTLAB_CCACHE=OFF: none.
option(PRTLAB_CCACHE "Compile through ccache when it is installed" ON)
set(PRTLAB_CCACHE_DIR "${CMAKE_SOURCE_DIR}/.cache/ccache" CACHE PATH "ccache's cache directory")
set(PRTLAB_CCACHE_BASEDIR "${CMAKE_SOURCE_DIR}" CACHE PATH "ccache's base_dir")
# A compiler that already is ccache (Debian's /usr/lib/ccache links, or a wrapper script that
# runs it, as on the course's development machine) keeps its own cache: a second one around it
# would only store every object twice.
file(REAL_PATH "${CMAKE_CXX_COMPILER}" prtlab_cxx_real)
get_filename_component(prtlab_cxx_name "${prtlab_cxx_real}" NAME)
set(prtlab_cxx_head "")
file(SIZE "${prtlab_cxx_real}" prtlab_cxx_size)
if(prtlab_cxx_size LESS 65536)
  file(READ "${prtlab_cxx_real}" prtlab_cxx_head LIMIT 4096)
endif()
if(prtlab_cxx_name STREQUAL "ccache" OR prtlab_cxx_head MATCHES "^#!.*ccache")
  set(prtlab_compiler_is_ccache ON)
endif()
if(PRTLAB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER AND NOT prtlab_compiler_is_ccache)
  find_program(PRTLAB_CCACHE_PROGRAM ccache)
  if(PRTLAB_CCACHE_PROGRAM)
    file(MAKE_DIRECTORY "${PRTLAB_CCACHE_DIR}")
    # Only its owner: a cache another user could write would hand later builds its objects.
    file(CHMOD "${PRTLAB_CCACHE_DIR}" DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
    # hash_dir off: the build directory's path is no part of a result (Release: no -g).
    # sloppiness=locale: LANG and LC_* are not hashed; the grader's trusted steps run with
    # C.UTF-8 (sandbox.clean_env), the student's make build with theirs, and every compile
    # of the template missed (a cached warning may come back in another language).
    set(prtlab_launcher "${CMAKE_COMMAND}" -E env "CCACHE_DIR=${PRTLAB_CCACHE_DIR}"
        "CCACHE_BASEDIR=${PRTLAB_CCACHE_BASEDIR}" CCACHE_NOHASHDIR=1 CCACHE_SLOPPINESS=locale
        "${PRTLAB_CCACHE_PROGRAM}")
    set(CMAKE_C_COMPILER_LAUNCHER ${prtlab_launcher})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${prtlab_launcher})
  endif()
endif()
