# Placeholder until the module's sources land: an interface target so the build configures.
add_library(prtlab_visibility INTERFACE)
target_link_libraries(prtlab_visibility INTERFACE prtlab_core)
