# Placeholder until the module's sources land: an interface target so the build configures.
add_library(prtlab_viewer INTERFACE)
target_link_libraries(prtlab_viewer INTERFACE prtlab_core)
