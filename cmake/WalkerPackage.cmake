# The installed package: public headers under include/walker/, the libraries, and a
# package config so that a consumer writes
#   find_package(walker REQUIRED)
#   target_link_libraries(app PRIVATE walker::verification)   # or walker::control, ...
# Exported targets (walker::<name>):
#   control       the pure laws, PSS, sensors, references, gait (Eigen only)
#   morphology    model files, presets, URDF export and import (no Simbody)
#   model         the Simbody System built from a model file (walker::morphology, Simbody)
#   simbody       the host: a Force that runs a law in a Simbody System
#   verification  simulation, checks, suites, runner, reports
#   simtk         Simbody itself, compiled with -UNDEBUG (the Simbody ABI trap)
#
# Includes: every project header is included as <walker/<dir>/<file>.hpp>, installed and in
# the tree alike.  In the build tree, ${PROJECT_BINARY_DIR}/include/walker is a symbolic link
# to the source root, so <walker/model/robot.hpp> is model/robot.hpp.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(WALKER_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
if(NOT IS_SYMLINK ${WALKER_INCLUDE_DIR}/walker)
  file(MAKE_DIRECTORY ${WALKER_INCLUDE_DIR})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR} ${WALKER_INCLUDE_DIR}/walker SYMBOLIC)
endif()

# walker_includes(<target>): the include directories of a project target.
function(walker_includes target)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${WALKER_INCLUDE_DIR}>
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

# Headers only the sources include (file formats' internals, what the report's files share).
set(WALKER_PRIVATE_HEADERS json_model.hpp json_reader.hpp robot_file.hpp report_internal.hpp)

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
  foreach(dir controller io model verification)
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
