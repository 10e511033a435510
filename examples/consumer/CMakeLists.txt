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

# A robot standing in a Simbody System under a hosted law, with the suite's checks.
add_executable(stand stand.cpp)
target_link_libraries(stand PRIVATE walker::verification)
target_compile_features(stand PRIVATE cxx_std_17)
