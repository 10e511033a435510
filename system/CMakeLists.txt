# A Simbody legged System as the host reads it (host::LeggedSystem, docs/dev.md "Layers"):
# the one record of joints, feet and bodies.  Below the host and the walker's model alike, so
# that the host links without the morphology, JSON and URDF library.
add_library(walker_system STATIC legged_system.cpp ground_contact.cpp)
walker_layer(walker_system system)
walker_export(walker_system system)
target_link_libraries(walker_system PUBLIC walker_core walker_simbody)
