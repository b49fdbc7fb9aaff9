# Placeholder until the module's sources land: an interface target so the build configures.
add_library(prtlab_sh INTERFACE)
target_link_libraries(prtlab_sh INTERFACE prtlab_core)
