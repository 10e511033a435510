# What every layer shares (docs/dev.md, "Layers"): the physical constants, enum names, safe
# names, the strict JSON reader, SplitMix64, the energy ledger and the host's Mode.  Pure:
# no Simbody, no Eigen; above io/ only (the JSON reader reads files through it).
add_library(walker_core STATIC json_reader.cpp safe_name.cpp)
walker_layer(walker_core core)
walker_export(walker_core core)
target_link_libraries(walker_core PUBLIC nlohmann_json::nlohmann_json PRIVATE walker_io)
# Position-independent: the pure controller links it into plugins (controller/plugin.hpp).
set_target_properties(walker_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
