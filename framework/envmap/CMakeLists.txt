# Placeholder until the module's sources land: an interface target so the build configures.
add_library(prtlab_envmap INTERFACE)
target_link_libraries(prtlab_envmap INTERFACE prtlab_core)
