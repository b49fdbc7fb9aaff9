# embed_files.cmake — run as `cmake -DOUT=… -DFUNCTION=… -DROOT=… -DFILES=a;b -P embed_files.cmake`
# (prtlab_embed_files in core/CMakeLists.txt sets this up as a build step): writes OUT, a C++
# source defining `const std::vector<prt::EmbeddedFile>& prt::FUNCTION()` that holds each file
# of FILES, named by its file name and by its path relative to ROOT (core/embedded_file.h).
# Rerun by the build whenever one of the files changes.
#   default  each file a raw string literal (the framework's GLSL).
#   -DBLOCK_SIZE=N -DSECTION=S  all files in one zero-padded char[N] in the ELF section S, as
#            name\0path\0text\0 per file (core/embedded_file.h, parse_embedded_block): the lesson's
#            GLSL. Its size and place do not depend on the text, so a shader edit changes those
#            N bytes of the linked binary and nothing else (core/executable_identity.h).
#            Files that do not fit stop the build with their size and N.
foreach(v OUT FUNCTION ROOT FILES)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "embed_files.cmake: -D${v}=… is required")
  endif()
endforeach()
set(delim "prtlab_embed")
set(body "")
set(block "")
set(block_bytes 0)
foreach(f IN LISTS FILES)
  file(READ "${f}" text)
  string(FIND "${text}" ")${delim}\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "embed_files.cmake: ${f} contains the raw-string delimiter )${delim}\"")
  endif()
  get_filename_component(name "${f}" NAME)
  file(RELATIVE_PATH rel "${ROOT}" "${f}")
  string(APPEND body "      {\"${name}\", \"${rel}\", R\"${delim}(${text})${delim}\"},\n")
  # Separate literals: a "\0" followed by a digit would read as another octal escape.
  string(APPEND block "    \"${name}\" \"\\0\" \"${rel}\" \"\\0\" R\"${delim}(${text})${delim}\" \"\\0\"\n")
  string(LENGTH "${name}${rel}${text}" n)  # bytes (CMake counts bytes, not characters)
  math(EXPR block_bytes "${block_bytes} + ${n} + 3")
endforeach()
if(DEFINED BLOCK_SIZE)
  # One byte more than the files: the empty name that ends the list.
  math(EXPR need "${block_bytes} + 1")
  if(need GREATER BLOCK_SIZE)
    message(FATAL_ERROR "embed_files.cmake: ${FILES} take ${need} bytes embedded, more than the "
            "${BLOCK_SIZE} the binary reserves for them (BLOCK_SIZE of ${FUNCTION}(), "
            "framework/transfer/CMakeLists.txt)")
  endif()
  # The code comes first and the text last, so that no line number the compiler records (the
  # line table, ASan's global locations) moves with the text; prtlab_add_lesson compiles this
  # source without debug info, which would hold a copy of the text.
  string(CONCAT code
"namespace {\n"
"extern const char block[${BLOCK_SIZE}];\n"
"}  // namespace\n\n"
"const std::vector<EmbeddedFile>& ${FUNCTION}() {\n"
"  static const std::vector<EmbeddedFile> files = parse_embedded_block(block, sizeof block);\n"
"  return files;\n"
"}\n\n"
"namespace {\n"
"// ${need} of ${BLOCK_SIZE} bytes used; the rest is zeros. Read only through its address (by\n"
"// parse_embedded_block, in another translation unit), so no code depends on the text.\n"
"[[gnu::section(\"${SECTION}\"), gnu::used]] const char block[${BLOCK_SIZE}] =\n"
"${block}"
"    ;\n"
"}  // namespace\n")
else()
  string(CONCAT code
"const std::vector<EmbeddedFile>& ${FUNCTION}() {\n"
"  static const std::vector<EmbeddedFile> files = {\n"
"${body}"
"  };\n"
"  return files;\n"
"}\n")
endif()
file(WRITE "${OUT}.tmp"
"// Generated at build time by framework/core/embed_files.cmake — do not edit.\n"
"#include \"core/embedded_file.h\"\n\n"
"namespace prt {\n\n"
"${code}\n"
"}  // namespace prt\n")
# Replace only on change, so that an unchanged shader does not recompile its users.
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUT}.tmp" "${OUT}")
file(REMOVE "${OUT}.tmp")
