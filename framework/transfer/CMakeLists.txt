# Placeholder until the module's sources land: an interface target so the build configures.
add_library(prtlab_transfer INTERFACE)
target_link_libraries(prtlab_transfer INTERFACE prtlab_core)
