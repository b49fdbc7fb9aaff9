# The interactive viewer: GLFW window + swapchain + Dear ImGui over the renderer's passes.
# Debian's libimgui-dev ships libimgui.a with the GLFW and Vulkan backends compiled in
# (pkg-config imgui); only the objects the viewer references are linked.
find_package(glfw3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

add_library(prtlab_viewer STATIC
  swapchain.cpp
  viewer.cpp
)
target_link_libraries(prtlab_viewer PUBLIC prtlab_render prtlab_glossy PRIVATE glfw PkgConfig::IMGUI)
target_compile_options(prtlab_viewer PRIVATE -Wno-missing-field-initializers)
