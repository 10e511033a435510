# A program of your own against the installed walker package:
#   cmake --install build --prefix $HOME/walker
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=$HOME/walker
#   cmake --build consumer-build && consumer-build/stand
cmake_minimum_required(VERSION 3.18)
project(walker_consumer LANGUAGES CXX)

find_package(walker 0.1 REQUIRED)

# The pure laws alone: Eigen, no Simbody.
add_executable(pure_law pure_law.cpp)
target_link_libraries(pure_law PRIVATE walker::control)
target_compile_features(pure_law PRIVATE cxx_std_17)

# Simbody Systems under hosted laws, with the suite's checks:
#   stand           a model file (a preset or an imported URDF) under law (22)
#   legged_by_hand  a quadruped built by hand in plain Simbody (host::LeggedSystem), law (22)
#   own_law         a law of your own, registered (control::registerLaw), run through a suite
foreach(program stand legged_by_hand own_law)
  add_executable(${program} ${program}.cpp)
  target_link_libraries(${program} PRIVATE walker::verification)
  target_compile_features(${program} PRIVATE cxx_std_17)
endforeach()

# A plugin: the same law as own_law's, for `walker --plugin libmy_law.so <command>`.
add_library(my_law MODULE my_law.cpp)
target_link_libraries(my_law PRIVATE walker::control)
target_compile_features(my_law PRIVATE cxx_std_17)
