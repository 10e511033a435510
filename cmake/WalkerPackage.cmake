# The installed package: public headers under include/walker/, the libraries, and a
# package config so that a consumer writes
#   find_package(walker REQUIRED)
#   target_link_libraries(app PRIVATE walker::verification)   # or walker::control, ...
# Exported targets (walker::<name>), one per layer (docs/dev.md, "Layers"):
#   io            safe file input, atomic output, processes, gnuplot (C++ and POSIX only)
#   core          constants, enum names, safe names, the JSON reader, SplitMix64, the
#                 ledger, the host's Mode: what every layer shares (no Simbody, no Eigen)
#   control       the pure laws, PSS, sensors, references, gait (Eigen only)
#   morphology    model files, presets, URDF export and import (no Simbody)
#   system        a Simbody legged System as the host reads it (host::LeggedSystem)
#   simbody       the host: a Force that runs a law in any legged System (no morphology)
#   model         the Simbody System built from a model file (walker::morphology, Simbody)
#   verification  the oracle, simulation, checks, suites, reports, runner (six stages)
#   simtk         Simbody itself, compiled with -UNDEBUG (the Simbody ABI trap)
#
# Includes: every project header is included as <walker/<dir>/<file>.hpp>, installed and in
# the tree alike.  In the build tree each layer's target has an include root of its own,
# ${PROJECT_BINARY_DIR}/layers/<dir>/, that holds symbolic links to the headers of its folder
# alone (walker_layer below), and it sees the headers of the layers it links through their
# roots: a header of a layer it does not link is not found.  cmake/CheckLayers.cmake checks
# the allowed edges in the sources themselves.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# walker_layer(<target> <dir>): <target>'s include root holds the headers under <dir>, its
# subfolders' too but for those that are layers of their own (cmake/Layers.cmake: model/ does
# not hold model/simbody/'s), staged at configure time as symbolic links
# <root>/walker/<dir>/<path>; a header added is staged by the next configure, which the
# glob makes the build run.
include(${CMAKE_CURRENT_LIST_DIR}/Layers.cmake)
function(walker_layer target dir)
  string(REPLACE "/" "_" tag "${dir}")
  set(root ${PROJECT_BINARY_DIR}/layers/${tag})
  file(REMOVE_RECURSE ${root})
  file(MAKE_DIRECTORY ${root}/walker/${dir})
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/${dir}
       ${PROJECT_SOURCE_DIR}/${dir}/*.hpp ${PROJECT_SOURCE_DIR}/${dir}/*.h)
  foreach(h ${headers})
    set(other_layer FALSE)
    foreach(l ${walker_layer_folders})
      if(l MATCHES "^${dir}/(.*)$")
        if(h MATCHES "^${CMAKE_MATCH_1}/")
          set(other_layer TRUE)
        endif()
      endif()
    endforeach()
    if(NOT other_layer)
      get_filename_component(sub ${h} DIRECTORY)
      file(MAKE_DIRECTORY ${root}/walker/${dir}/${sub})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${dir}/${h} ${root}/walker/${dir}/${h} SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${root}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  )
endfunction()

# walker_export(<target> <name>): exported (and aliased in the tree) as walker::<name>.
set_property(GLOBAL PROPERTY WALKER_EXPORTED "")
function(walker_export target name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(walker::${name} ALIAS ${target})
  set_property(GLOBAL APPEND PROPERTY WALKER_EXPORTED ${target})
endfunction()

# Headers only the sources include (file formats' internals, what the files of the host, the
# morphology, the URDF import, the checks, the trial row, the report and the runner share).
set(WALKER_PRIVATE_HEADERS json_model.hpp json_reader.hpp robot_file.hpp report_internal.hpp
    host_impl.hpp morphology_internal.hpp urdf_importer.hpp
    checks_internal.hpp trial_row_internal.hpp runner_internal.hpp)

function(walker_install)
  get_property(targets GLOBAL PROPERTY WALKER_EXPORTED)
  install(TARGETS ${targets} EXPORT walkerTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS walker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(excluded PATTERN configs EXCLUDE PATTERN presets EXCLUDE PATTERN suites EXCLUDE)
  foreach(h ${WALKER_PRIVATE_HEADERS})
    list(APPEND excluded PATTERN ${h} EXCLUDE)
  endforeach()
  foreach(dir core io controller system model verification)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/walker/${dir}
            FILES_MATCHING PATTERN "*.hpp" ${excluded})
  endforeach()
  set(cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/walker)
  install(EXPORT walkerTargets NAMESPACE walker:: DESTINATION ${cmake_dir})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/walkerConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/walkerConfig.cmake
                                INSTALL_DESTINATION ${cmake_dir})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/walkerConfigVersion.cmake
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/walkerConfig.cmake
                ${PROJECT_BINARY_DIR}/walkerConfigVersion.cmake
          DESTINATION ${cmake_dir})
endfunction()
