cmake_minimum_required(VERSION 3.18)
project(metamorphic_walker VERSION 0.1.0 LANGUAGES CXX)

# Optimised by default.  Debian's libSimTK* are built without -DNDEBUG and the layout of
# SimTK::CacheEntryInfo depends on it (SIMBODY-NOTES.md): client code compiled with
# -DNDEBUG crashes in realizeTopology().  So every build type here keeps NDEBUG off.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REGEX REPLACE "(^| )[-/]DNDEBUG( |$)" " " CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
endforeach()
set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "Release flags (no -DNDEBUG: Simbody ABI)" FORCE)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Simbody REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(urdfdom REQUIRED)  # URDF import (model/urdf_import.cpp); tests read exports back
find_package(Boost 1.70 REQUIRED COMPONENTS unit_test_framework)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# The project version from git describe, for reports.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE WALKER_GIT_DESCRIBE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT WALKER_GIT_DESCRIBE)
  set(WALKER_GIT_DESCRIBE "unknown")
endif()

# One interface target carrying Simbody, with a precompiled header: few translation
# units include Simbody, and they share one PCH.
add_library(walker_simbody INTERFACE)
target_link_libraries(walker_simbody INTERFACE SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(walker_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})

add_subdirectory(model)
add_subdirectory(controller)
add_subdirectory(verification)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(benchmarks)
endif()
