# Placeholder until the module's sources land: an interface target so the build configures.
add_library(prtlab_scene INTERFACE)
target_link_libraries(prtlab_scene INTERFACE prtlab_core)
