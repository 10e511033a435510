cmake_minimum_required(VERSION 3.18)

# Optimised by default, without -DNDEBUG.  Debian's libSimTK* are built without -DNDEBUG and
# the layout of SimTK::CacheEntryInfo depends on it: client code compiled with -DNDEBUG
# crashes in realizeTopology().  The Release flags default to -O2 (a cache entry set before
# project(), so -DCMAKE_CXX_FLAGS_RELEASE=... overrides it), and -DNDEBUG is removed from
# every build type's flags below, whatever they are.  Consumers of the installed package get
# -UNDEBUG from walker::model (cmake/WalkerPackage.cmake).
if(NOT DEFINED CMAKE_CXX_FLAGS_RELEASE)
  set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING
      "Flags for Release builds (-DNDEBUG is removed from every build type: Simbody ABI)")
endif()

# The version is written once, in controller/version.hpp (a plugin's fingerprint carries it).
file(STRINGS controller/version.hpp walker_version_line REGEX "^#define WALKER_CONTROL_VERSION ")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" walker_version "${walker_version_line}")
if(NOT walker_version)
  message(FATAL_ERROR "controller/version.hpp: no WALKER_CONTROL_VERSION \"X.Y.Z\" line")
endif()
project(metamorphic_walker VERSION ${walker_version} LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (default Release)" FORCE)
endif()
foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL DEBUG)
  string(REGEX REPLACE "(^| )[-/]DNDEBUG( |$)" " " CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
endforeach()

option(WALKER_BUILD_TESTS "Build the tests (Boost.Test executables run by CTest)" ON)
option(WALKER_BUILD_BENCHMARKS "Build walker-bench and walker-profile (when Google Benchmark is found)" ON)
option(WALKER_BUILD_EXAMPLES "Test the installed package with examples/consumer (a CTest test)" ON)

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
find_package(Threads REQUIRED)
# walker falsify's search: NLopt's C++ interface (Debian: libnlopt-cxx-dev, whose config is in
# cmake/nlopt_cxx; the C library's cmake/nlopt has another target)
find_package(NLopt REQUIRED CONFIG NAMES nlopt_cxx NLopt
             HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)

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

# Coverage of the law core (tools/coverage.sh, docs/dev.md): the target walker-cov, the law
# core (controller/, controller/simbody/) compiled again with gcov instrumentation and linked
# with the build's other objects, so that the simulations it measures run at full speed and
# the build compiles only the core again.  GCC only (gcovr reads gcc's gcov).
option(WALKER_COVERAGE "The target walker-cov: walker with controller/ and controller/simbody/ instrumented for gcov (tools/coverage.sh)" OFF)
if(WALKER_COVERAGE AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  message(FATAL_ERROR "WALKER_COVERAGE needs GCC (gcov and gcovr): configure with CXX=g++, "
                      "not ${CMAKE_CXX_COMPILER_ID}")
endif()

# The project version from git describe, for reports.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE WALKER_GIT_DESCRIBE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT WALKER_GIT_DESCRIBE)
  set(WALKER_GIT_DESCRIBE "unknown")
endif()

# Public headers, the exported targets walker::control, walker::model, walker::simbody,
# walker::verification and the package config (cmake --install).
include(${PROJECT_SOURCE_DIR}/cmake/WalkerPackage.cmake)

# One interface target carrying Simbody, with a precompiled header: few translation
# units include Simbody, and they share one PCH.
add_library(walker_simbody INTERFACE)
target_link_libraries(walker_simbody INTERFACE SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(walker_simbody SYSTEM INTERFACE $<BUILD_INTERFACE:${Simbody_INCLUDE_DIR}>)
target_compile_options(walker_simbody INTERFACE -UNDEBUG)  # the Simbody ABI, see above
walker_export(walker_simbody simtk)

# The Python module (python/: pybind11) links the static libraries into a shared object, so
# they are all position-independent when it is built: -fPIC on every translation unit, the
# executables' too, so that the precompiled header the targets share (REUSE_FROM
# walker_model) is built and used with the same flags (POSITION_INDEPENDENT_CODE would give
# the executables -fPIE, and gcc then ignores the header).
if(WALKER_SANITIZE)
  set(_python_default OFF)  # an ASan library cannot be loaded into a plain python3
else()
  set(_python_default ON)
endif()
option(WALKER_BUILD_PYTHON "Build the Python module walker (pybind11-dev)" ${_python_default})
if(WALKER_BUILD_PYTHON)
  add_compile_options(-fPIC)
endif()

# Unity builds: a library of many files is compiled eight files to a translation unit, so
# that Simbody's, Eigen's and nlohmann/json's headers and inline code are compiled once per
# eight files rather than once per file (docs/dev.md, "Build time": the build takes about a
# third less).  Every file still compiles on its own: -DWALKER_UNITY_BUILD=OFF builds them
# one by one (quicker to rebuild after a change to one file).
option(WALKER_UNITY_BUILD "Compile the libraries of many files eight files to a translation unit" ON)
function(walker_unity target)
  if(WALKER_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

# The layers, lowest first (docs/dev.md, "Layers"; cmake/CheckLayers.cmake checks the edges).
add_subdirectory(io)
add_subdirectory(core)
add_subdirectory(system)
add_subdirectory(controller)
add_subdirectory(model)
add_subdirectory(verification)
add_subdirectory(apps)

if(WALKER_BUILD_EXAMPLES)
  # The example plugin (examples/consumer/my_law.cpp), built here too, so that the tests run
  # it through the walker command: build/examples/libmy_law.so.
  add_library(my_law MODULE examples/consumer/my_law.cpp)
  target_link_libraries(my_law PRIVATE walker_controller)
  set_target_properties(my_law PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
endif()

walker_install()

if(WALKER_BUILD_TESTS OR WALKER_BUILD_EXAMPLES OR WALKER_BUILD_FUZZERS)
  enable_testing()
endif()

# Allocation counting (replaces operator new, interposes malloc): linked as objects into
# the executables that count, test_laws and walker-bench.
if(WALKER_BUILD_TESTS OR WALKER_BUILD_BENCHMARKS)
  add_library(walker_alloc_count OBJECT tests/support/alloc_count.cpp)
  walker_layer(walker_alloc_count tests/support)
  target_link_libraries(walker_alloc_count PUBLIC ${CMAKE_DL_LIBS})
endif()

if(WALKER_BUILD_TESTS)
  find_package(Boost 1.70 REQUIRED COMPONENTS unit_test_framework)
  add_subdirectory(tests)
endif()

if(WALKER_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(WALKER_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(WALKER_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(benchmarks)
  else()
    message(STATUS "Google Benchmark not found: walker-bench and walker-profile are not built")
  endif()
endif()

if(WALKER_BUILD_EXAMPLES)
  # Installs this build into a scratch prefix, then configures, builds and runs
  # examples/consumer against it in a fresh build directory.
  add_test(NAME installed_package_consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
                   -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-test
                   -P ${PROJECT_SOURCE_DIR}/cmake/ConsumerTest.cmake)
endif()
