# Placeholder until the module's sources land: an interface target so the build configures.
add_library(prtlab_sampling INTERFACE)
target_link_libraries(prtlab_sampling INTERFACE prtlab_core)
