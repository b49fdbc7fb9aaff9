# The applications over the framework library: the lecture demos, the report's sweeps and the
# interactive viewer. Each is its own library, linked by the CLI (framework/cli) and by its
# own tests; the framework library (prtlab::framework) and the lesson libraries never link
# them.

# What the demos and the report share: the machine and repository they run on, and headless
# Vulkan frames of in-memory PRT data (a CPU fallback where the build has no renderer).
add_library(prtlab_app_common STATIC
  common/hybrid_truth.cpp
  common/machine_info.cpp
  common/vulkan_frame.cpp
)
target_link_libraries(prtlab_app_common PUBLIC prtlab::framework nlohmann_json::nlohmann_json)
target_compile_definitions(prtlab_app_common PRIVATE PRTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(PRTLAB_WITH_RENDER)  # the ASan build has no renderer: vulkan_frame.h then reports why
  target_link_libraries(prtlab_app_common PRIVATE prtlab_render)
  target_compile_definitions(prtlab_app_common PRIVATE PRTLAB_APPS_WITH_RENDER=1)
endif()

# `prtlab demo`: the lecture's figures (docs/lecture-demos.md).
add_library(prtlab_app_demos STATIC
  demos/lecture_demos.cpp
  demos/hybrid_demos.cpp
)
target_link_libraries(prtlab_app_demos PUBLIC prtlab_app_common)
prtlab_add_test(test_app_demos
  SOURCES demos/tests/lecture_demos_test.cpp
  LIBS prtlab_app_demos)
# The hybrid demos run end to end (synthetic sun scene, reference lesson): a lesson is needed.
if(EXISTS ${PROJECT_SOURCE_DIR}/reference/CMakeLists.txt)  # defined later: by path
  prtlab_add_test(test_app_hybrid_demos
    SOURCES demos/tests/hybrid_demos_test.cpp
    LIBS prtlab_app_demos prtlab_lesson_reference)
endif()

# `prtlab report`: the sweeps of docs/report.md.
add_library(prtlab_app_report STATIC
  report/report_sweeps.cpp
  report/scene_sweeps.cpp
  report/glossy_sweep.cpp
  report/hybrid_sweep.cpp
)
target_link_libraries(prtlab_app_report PUBLIC prtlab_app_common)

# `prtlab view`: GLFW window + swapchain + Dear ImGui over the renderer's passes (viewer.h
# lists the parts). What needs no window — the orbit camera, the frame timer, the test script —
# is tested on its own, also in the ASan build (which has no renderer).
add_library(prtlab_app_viewer_parts STATIC
  viewer/orbit_camera.cpp
)
target_link_libraries(prtlab_app_viewer_parts PUBLIC prtlab_scene)
prtlab_add_test(test_app_viewer
  SOURCES viewer/tests/viewer_parts_test.cpp
  LIBS prtlab_app_viewer_parts)
# Debian's libimgui-dev ships libimgui.a with the GLFW and Vulkan backends compiled in
# (pkg-config imgui); only the objects the viewer references are linked.
if(PRTLAB_WITH_RENDER)
  find_package(glfw3 REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  add_library(prtlab_app_viewer STATIC
    viewer/capture.cpp
    viewer/hybrid_lights.cpp
    viewer/input.cpp
    viewer/panel.cpp
    viewer/prt_source.cpp
    viewer/swapchain.cpp
    viewer/viewer.cpp
    viewer/window.cpp
  )
  target_link_libraries(prtlab_app_viewer PUBLIC prtlab_app_viewer_parts prtlab_render prtlab_glossy
                        PRIVATE glfw PkgConfig::IMGUI)
  # `VkFooCreateInfo ci{VK_STRUCTURE_TYPE_...}` (sType set, the rest zero) is the Vulkan idiom.
  target_compile_options(prtlab_app_viewer PRIVATE -Wno-missing-field-initializers)
endif()
