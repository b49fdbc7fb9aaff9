# Placeholder until the module's sources land: an interface target so the build configures.
add_library(prtlab_mesh INTERFACE)
target_link_libraries(prtlab_mesh INTERFACE prtlab_core)
