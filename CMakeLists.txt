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
find_package(Boost 1.70 REQUIRED COMPONENTS unit_test_framework)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Sanitizers (docs/dev.md): -DWALKER_SANITIZE=ON means address;undefined; any list of
# -fsanitize= names may be given instead.  "undefined" brings float-cast-overflow too (a
# double out of an integer's range, e.g. a step budget of 1e30, is undefined behaviour
# that GCC's "undefined" leaves out).  Every report is fatal.  Still no -DNDEBUG: the
# Simbody ABI trap above holds for sanitized builds too.
set(WALKER_SANITIZE "" CACHE STRING "Sanitizers: ON (= address;undefined) or a ;-list of -fsanitize= names")
if(WALKER_SANITIZE)
  if(WALKER_SANITIZE STREQUAL "ON" OR WALKER_SANITIZE STREQUAL "TRUE" OR WALKER_SANITIZE STREQUAL "1")
    set(_walker_sanitizers address undefined)
  else()
    set(_walker_sanitizers ${WALKER_SANITIZE})
  endif()
  if("undefined" IN_LIST _walker_sanitizers)
    list(APPEND _walker_sanitizers float-cast-overflow)
  endif()
  list(REMOVE_DUPLICATES _walker_sanitizers)
  string(JOIN "," _walker_sanitize_flag ${_walker_sanitizers})
  message(STATUS "walker: sanitizers ${_walker_sanitize_flag}")
  add_compile_options(-fsanitize=${_walker_sanitize_flag} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${_walker_sanitize_flag})
endif()

# libFuzzer harnesses of the loaders (fuzz/, docs/dev.md): clang only.  Every library is
# then built with coverage instrumentation (-fsanitize=fuzzer-no-link).
option(WALKER_BUILD_FUZZERS "Build the libFuzzer harnesses in fuzz/ (needs clang)" OFF)
if(WALKER_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WALKER_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                        "CC=clang CXX=clang++ (Debian: apt-get install clang libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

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

add_subdirectory(io)
add_subdirectory(model)
add_subdirectory(controller)
add_subdirectory(verification)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
if(WALKER_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(benchmarks)
endif()
