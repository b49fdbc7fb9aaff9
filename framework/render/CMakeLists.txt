# Placeholder until the module's sources land: an interface target so the build configures.
add_library(prtlab_render INTERFACE)
target_link_libraries(prtlab_render INTERFACE prtlab_core)
