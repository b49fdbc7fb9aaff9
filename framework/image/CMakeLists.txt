# Placeholder until the module's sources land: an interface target so the build configures.
add_library(prtlab_image INTERFACE)
target_link_libraries(prtlab_image INTERFACE prtlab_core)
