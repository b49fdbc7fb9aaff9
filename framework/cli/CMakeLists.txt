# The CLI's commands, compiled once and linked into both binaries.
add_library(prtlab_cli STATIC
  args.cpp
  commands.cpp
  cmd_info.cpp
  info_text.cpp
  envmap_arg.cpp
  cmd_project.cpp
  cmd_precompute.cpp
  cmd_bench.cpp
  bench_scale.cpp
  cmd_sh_eval.cpp
  cmd_rotate_light.cpp
  cmd_report.cpp
  cmd_demo.cpp
  cmd_glossy_apply.cpp
  cmd_extract_lights.cpp
)
target_link_libraries(prtlab_cli PUBLIC prtlab::framework prtlab_app_demos prtlab_app_report
                      nlohmann_json::nlohmann_json)
if(PRTLAB_WITH_RENDER)  # the Vulkan commands (the ASan build has no renderer)
  target_sources(prtlab_cli PRIVATE cmd_render.cpp cmd_view.cpp bench_render.cpp)
  target_link_libraries(prtlab_cli PRIVATE prtlab_app_viewer)
  target_compile_definitions(prtlab_cli PRIVATE PRTLAB_WITH_RENDER=1)
endif()

# prtlab_add_cli(EXE LESSON_LIB LESSON_NAME): the `prtlab` binary for one lesson library
# (installed into <prefix>/bin; its lesson's shaders go to <prefix>/share/prtlab/shaders/<name>,
# prtlab_add_lesson)
# (prtlab_add_lesson, framework/transfer/CMakeLists.txt). main.cpp is compiled into each
# executable: it hands the lesson library's parts_lesson() to the commands. The binary is built
# only after the library passed its lesson check (lesson-check-<name> links it against the
# lesson API alone), so a lesson that calls framework code does not build.
function(prtlab_add_cli exe lesson_lib lesson_name)
  add_executable(${exe} ${PROJECT_SOURCE_DIR}/framework/cli/main.cpp)
  target_link_libraries(${exe} PRIVATE prtlab_cli ${lesson_lib})
  add_dependencies(${exe} lesson-check-${lesson_name})
  install(TARGETS ${exe} RUNTIME DESTINATION bin)
endfunction()
