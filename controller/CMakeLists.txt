# The laws, one file each (laws/law_file.hpp), taken from the one list that names them.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/laws/list.hpp walker_law_lines REGEX "^WALKER_LAW\\(")
set(WALKER_LAW_SOURCES laws/replay_kit.cpp)
foreach(line ${walker_law_lines})
  string(REGEX REPLACE "^WALKER_LAW\\(([A-Za-z0-9_]+),.*" "\\1" law "${line}")
  list(APPEND WALKER_LAW_SOURCES laws/${law}.cpp)
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS laws/list.hpp)

# The pure controller core: Eigen only, no Simbody (it could run on the robot).
add_library(walker_controller STATIC measurement.cpp pss.cpp laws.cpp law_table.cpp reference.cpp sensors.cpp
            gait.cpp ${WALKER_LAW_SOURCES})
walker_layer(walker_controller controller)
walker_export(walker_controller control)
target_link_libraries(walker_controller PUBLIC walker_core Eigen3::Eigen)
# A law file defines its evaluate, reference and kDefinition in its own unnamed namespace
# (laws/law_file.hpp): each stays a translation unit of its own.
walker_unity(walker_controller)
set_source_files_properties(${WALKER_LAW_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Position-independent: plugins (controller/plugin.hpp) and the Python module link it into
# shared libraries.
set_target_properties(walker_controller PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The Simbody host: a Force::Custom that measures, calls a law, applies torques and
# integrates the energy ledger, in any legged System (system/): it links neither the
# morphology nor the walker's model.
add_library(walker_host STATIC simbody/host.cpp simbody/host_measure.cpp simbody/host_ledger.cpp
            simbody/host_hold.cpp)
walker_layer(walker_host controller/simbody)
target_link_libraries(walker_host PUBLIC walker_controller walker_system)
walker_export(walker_host simbody)

# -DWALKER_COVERAGE=ON (tools/coverage.sh): the law core's sources compiled once more, for
# gcov (at -O1, so that its lines and branches stay close to the source; atomic counters, so
# that a process's threads count exactly), into `walker-cov` (apps/CMakeLists.txt), which
# links them ahead of the uninstrumented libraries: every other object is the build's own.
if(WALKER_COVERAGE)
  add_library(walker_core_cov OBJECT EXCLUDE_FROM_ALL measurement.cpp pss.cpp laws.cpp
              law_table.cpp ${WALKER_LAW_SOURCES} reference.cpp sensors.cpp gait.cpp simbody/host.cpp
              simbody/host_measure.cpp simbody/host_ledger.cpp simbody/host_hold.cpp)
  target_link_libraries(walker_core_cov PRIVATE walker_host)  # their includes
  target_compile_options(walker_core_cov PRIVATE --coverage -O1 -fprofile-update=atomic)
endif()
