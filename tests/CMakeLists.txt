# One Boost.Test executable per source file it tests, run by CTest.  Labels from measured
# times (docs/dev.md, "Test labels"): "fast" for the tests that take at most 10 s each in an
# optimised build on a loaded 2-core machine (`ctest -L fast`: the sanitizer build of
# .ci/run runs them), "slow" for the others (SLOW).  SPLIT: one executable, two tests: its
# cases labelled `*boost::unit_test::label("slow")` run as <name>_slow (label slow), the
# rest as <name> (label fast).  A timeout makes a hang a failure.  The slow tests run suites
# on two workers (or two processes at once), so CTest counts each as two processors
# (`ctest -j2` runs one of them at a time, beside nothing else).
#
# The tests' own translation units are compiled without optimisation in the sanitizer build:
# the work they test runs in the libraries, which keep the build's flags, and an ASan + UBSan
# test file takes a third of the time at -O0 (docs/dev.md, "Sanitizers").
if(WALKER_SANITIZE)
  add_compile_options(-O0)
endif()

# Two precompiled headers every test reuses (a test file parses Boost.Test, nlohmann/json and
# Eigen in about 4 s, its own code in less): the tests of the pure layers get them alone, the
# tests that link the Simbody model get <Simbody.h> too, so that a pure test that includes
# Simbody unawares still fails to compile.  A test file defines no BOOST_TEST_MODULE (it would
# have to come before the header): main() is support/test_main.cpp's, in every test but
# test_worker (OWN_MAIN), which is also its own suite's worker.
set(_walker_test_pch <boost/test/unit_test.hpp> <nlohmann/json.hpp> <Eigen/Dense>
    <algorithm> <cmath> <filesystem> <fstream> <map> <sstream> <string> <vector>)
foreach(kind pure simbody)
  add_library(walker_test_pch_${kind} OBJECT support/pch.cpp)
  target_link_libraries(walker_test_pch_${kind} PRIVATE Boost::unit_test_framework
                        nlohmann_json::nlohmann_json Eigen3::Eigen)
  target_compile_definitions(walker_test_pch_${kind} PRIVATE BOOST_TEST_DYN_LINK)
endforeach()
target_link_libraries(walker_test_pch_simbody PRIVATE walker_simbody)
target_precompile_headers(walker_test_pch_pure PRIVATE ${_walker_test_pch})
target_precompile_headers(walker_test_pch_simbody PRIVATE <Simbody.h> ${_walker_test_pch})
add_library(walker_test_main STATIC support/test_main.cpp)
target_link_libraries(walker_test_main PUBLIC Boost::unit_test_framework)
target_compile_definitions(walker_test_main PUBLIC BOOST_TEST_DYN_LINK)
target_precompile_headers(walker_test_main REUSE_FROM walker_test_pch_pure)
# The libraries whose tests see <Simbody.h> (they link walker_model, directly or not).
set(_walker_simbody_libs walker_model walker_verification walker_apps)

function(walker_test name)
  cmake_parse_arguments(T "SLOW;SPLIT;OWN_MAIN" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${T_LIBS} Boost::unit_test_framework)
  if(NOT T_OWN_MAIN)
    target_link_libraries(${name} PRIVATE walker_test_main)
  endif()
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK
    WALKER_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WALKER_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  set(_pch walker_test_pch_pure)
  foreach(lib IN LISTS T_LIBS)
    if(lib IN_LIST _walker_simbody_libs)
      set(_pch walker_test_pch_simbody)
    endif()
  endforeach()
  target_precompile_headers(${name} REUSE_FROM ${_pch})
  set(_opts --log_level=warning --color_output=no)
  if(T_SPLIT)
    add_test(NAME ${name} COMMAND ${name} --run_test=!@slow ${_opts})
    add_test(NAME ${name}_slow COMMAND ${name} --run_test=@slow ${_opts})
    set_tests_properties(${name} PROPERTIES LABELS fast TIMEOUT 600)
    set_tests_properties(${name}_slow PROPERTIES LABELS slow TIMEOUT 1800 PROCESSORS 2)
  else()
    add_test(NAME ${name} COMMAND ${name} ${_opts})
    if(T_SLOW)
      set_tests_properties(${name} PROPERTIES LABELS slow TIMEOUT 1800 PROCESSORS 2)
    else()
      set_tests_properties(${name} PROPERTIES LABELS fast TIMEOUT 600)
    endif()
  endif()
  set_property(GLOBAL APPEND PROPERTY WALKER_TEST_TARGETS_${T_SLOW} ${name})
endfunction()

# io/
walker_test(test_io LIBS walker_io)

# model/
walker_test(test_morphology LIBS walker_morphology Eigen3::Eigen)
walker_test(test_json_reader LIBS walker_morphology)
walker_test(test_urdf LIBS walker_morphology urdfdom::urdfdom_model)

# Simbody model, host and simulation
# SPLIT: physics_balance_standing_and_drop and presets_stand_for_five_seconds simulate 14 s
# between them (test_walker_model_slow).
walker_test(test_walker_model SPLIT LIBS walker_verification urdfdom::urdfdom_model)
# SPLIT: the suite on an imported robot, the default gains' runs and the CLI's simulate and
# plot run as test_urdf_import_slow.
walker_test(test_urdf_import SPLIT LIBS walker_verification)
walker_test(test_held_damping SLOW LIBS walker_verification)
add_dependencies(test_urdf_import walker)  # runs the CLI
walker_test(test_robot LIBS walker_model)  # and walker_controller, through walker_morphology

# controller/
walker_test(test_pss LIBS walker_controller)
walker_test(test_laws LIBS walker_controller walker_alloc_count)
walker_test(test_control_reference LIBS walker_controller walker_alloc_count)
walker_test(test_host LIBS walker_verification)
walker_test(test_body_contact LIBS walker_verification)
walker_test(test_ground_contact LIBS walker_model)
walker_test(test_legged_system LIBS walker_verification)
walker_test(test_law_table LIBS walker_verification)

# verification/
walker_test(test_checks SLOW LIBS walker_verification)
walker_test(test_checks_known LIBS walker_verification)
walker_test(test_gas LIBS walker_verification)
walker_test(test_messages LIBS walker_verification)
walker_test(test_paper_claims LIBS walker_verification)
walker_test(test_report LIBS walker_verification)
walker_test(test_suite LIBS walker_verification)
walker_test(test_controller_file LIBS walker_verification)
walker_test(test_runner SLOW LIBS walker_verification)
walker_test(test_worker OWN_MAIN LIBS walker_verification)  # runs itself as the suite's workers
walker_test(test_gait LIBS walker_controller walker_morphology walker_alloc_count)
walker_test(test_sensors LIBS walker_controller)
walker_test(test_reference SLOW LIBS walker_verification)
walker_test(test_mutants SLOW LIBS walker_verification)
walker_test(test_csv_schema LIBS walker_verification)
walker_test(test_run_spec LIBS walker_verification)
walker_test(test_run_analysis LIBS walker_verification)
walker_test(test_run_reference LIBS walker_verification)
walker_test(test_junit LIBS walker_verification)
walker_test(test_check_table LIBS walker_verification)
walker_test(test_rigid_feet LIBS walker_verification)
walker_test(test_equilibrium LIBS walker_verification)
walker_test(test_stability LIBS walker_verification)

# apps/: the figures, the animation, the progress line
walker_test(test_plot LIBS walker_apps)
walker_test(test_progress LIBS walker_apps)
walker_test(test_animate LIBS walker_apps)

# The animation page in headless Chromium (Debian's chromium), and the check's own
# self-test on broken input (tests/browser/check_animation.py; /usr/bin/python3, no PyPI).
find_program(WALKER_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
# `robot`: an imported robot's run (tests/data/minipup.urdf, legs nearly straight).
foreach(kind page self_test robot)
  set(_args --walker $<TARGET_FILE:walker> --work ${CMAKE_CURRENT_BINARY_DIR}/browser_${kind})
  if(kind STREQUAL self_test)
    list(APPEND _args --self-test)
  elseif(kind STREQUAL robot)
    list(APPEND _args --urdf ${PROJECT_SOURCE_DIR}/tests/data/minipup.urdf
         --feet FL_foot,FR_foot,RR_foot,RL_foot
         --posture FL_hip_roll=-0.19,RL_hip_roll=-0.19,FR_hip_roll=0.19,RR_hip_roll=0.19,FL_hip_pitch=0.15,FR_hip_pitch=0.15,RL_hip_pitch=0.15,RR_hip_pitch=0.15,FL_knee=-0.3,FR_knee=-0.3,RL_knee=-0.3,RR_knee=-0.3)
  endif()
  add_test(NAME browser_animation_${kind}
           COMMAND ${WALKER_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/browser/check_animation.py ${_args})
  set_tests_properties(browser_animation_${kind} PROPERTIES LABELS browser TIMEOUT 300)
endforeach()

# The README's Slurm recipe, run on a single-node Slurm started on localhost (Debian's
# slurm-wlm; root only: skipped, exit status 77, for other users).
add_test(NAME slurm_recipe
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/run_slurm_test.sh $<TARGET_FILE:walker>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm_recipe)
set_tests_properties(slurm_recipe PROPERTIES LABELS slurm TIMEOUT 600 SKIP_RETURN_CODE 77)

# apps/plugins.cpp: the example plugin and one broken plugin per way a plugin can be wrong
# (tests/plugins/test_plugin.cpp).
if(TARGET my_law)
  set(_variants not_a_plugin other_version bad_law no_law throws unsafe_name)
  set(_defs "")
  set(_plugins "")
  list(LENGTH _variants _n)
  math(EXPR _last "${_n} - 1")
  foreach(i RANGE ${_last})
    list(GET _variants ${i} v)
    add_library(test_plugin_${v} MODULE plugins/test_plugin.cpp)
    target_link_libraries(test_plugin_${v} PRIVATE walker_controller)
    target_compile_definitions(test_plugin_${v} PRIVATE TEST_PLUGIN_VARIANT=${i})
    list(APPEND _plugins test_plugin_${v})
    list(APPEND _defs "TEST_PLUGIN_${v}=\"$<TARGET_FILE:test_plugin_${v}>\"")
  endforeach()
  walker_test(test_plugins LIBS walker_apps)
  target_compile_definitions(test_plugins PRIVATE ${_defs} MY_LAW_PLUGIN="$<TARGET_FILE:my_law>")
  add_dependencies(test_plugins walker my_law ${_plugins})
endif()

# A tenth law added the way the paper's are: one law file (tests/laws/toy.cpp) and its test,
# which installs it from its row, runs it through the host and the checks, and loads the
# same file as a plugin into the CLI (walker --plugin ... laws / verify --laws toy).
if(TARGET my_law)
  add_library(toy_law MODULE laws/toy.cpp)
  target_link_libraries(toy_law PRIVATE walker_controller)
  walker_test(test_toy_law LIBS walker_verification)
  target_sources(test_toy_law PRIVATE laws/toy.cpp)
  target_compile_definitions(test_toy_law PRIVATE TOY_LAW_PLUGIN="$<TARGET_FILE:toy_law>")
  add_dependencies(test_toy_law walker toy_law)
endif()

# apps/: the walker binary as a user runs it (bad input, failed writes, absurd options).
# SPLIT: the cases that run verify (merge of shards of different plans, --resume's plan
# check, --controller on every job) take two thirds of its time and run as test_cli_slow.
walker_test(test_cli SPLIT LIBS walker_io)
add_dependencies(test_cli walker)
# Issue 22: simulate's exploratory accuracies and --fast (runs the CLI; ungateEnergyChecks).
walker_test(test_fast LIBS walker_verification)
add_dependencies(test_fast walker)
# Unitree's A1 and Go1, ANYbotics' ANYmal B (tests/data/<robot>/) imported, standing, animated.
walker_test(test_real_robots LIBS walker_verification)  # the CSV schema
add_dependencies(test_real_robots walker)

# walker falsify (verification/runner/falsify_search.hpp, falsify.hpp)
walker_test(test_falsify_search LIBS walker_verification)
walker_test(test_falsify LIBS walker_verification)
add_dependencies(test_falsify walker)

# Last of the tests: `cmake --build build --target walker_fast_tests` builds what `ctest -L fast` runs and
# nothing else (the sanitizer build of .ci/run).
get_property(_fast GLOBAL PROPERTY WALKER_TEST_TARGETS_FALSE)
add_custom_target(walker_fast_tests DEPENDS ${_fast} walker)

# The layers (docs/dev.md, "Layers"): every folder's includes within the table of
# cmake/CheckLayers.cmake; and the check fails, naming file and line, on a tree with a model/
# include in the host, <Simbody.h> in a pure header or a folder without a row.
add_test(NAME layers_follow_the_table
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
add_test(NAME layer_check_rejects_a_broken_edge
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/layers-check-test
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayersTest.cmake)
set_tests_properties(layers_follow_the_table layer_check_rejects_a_broken_edge
                     PROPERTIES LABELS fast TIMEOUT 120)

# The default build type (none given) is optimised and keeps NDEBUG off; a user's own
# Release flags are kept, but for -DNDEBUG (a configure of this tree into a scratch dir).
add_test(NAME default_build_type_keeps_ndebug_off
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/default-build-test
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckDefaultBuild.cmake)
