# Thin command-line front ends.
add_executable(walker walker.cpp plot.cpp)
walker_includes(walker)
target_link_libraries(walker PRIVATE walker_verification CLI11::CLI11)
target_precompile_headers(walker REUSE_FROM walker_model)
