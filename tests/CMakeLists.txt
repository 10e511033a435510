# One Boost.Test executable per source file it tests, run by CTest.
function(walker_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${T_LIBS} Boost::unit_test_framework)
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK
    WALKER_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WALKER_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_test(NAME ${name} COMMAND ${name} --log_level=warning)
endfunction()

# model/
walker_test(test_morphology LIBS walker_morphology Eigen3::Eigen)
walker_test(test_urdf LIBS walker_morphology urdfdom::urdfdom_model)

# Simbody model, host and simulation (share the Simbody precompiled header)
walker_test(test_walker_model LIBS walker_verification urdfdom::urdfdom_model)
target_precompile_headers(test_walker_model REUSE_FROM walker_model)
walker_test(test_urdf_import LIBS walker_verification)
target_precompile_headers(test_urdf_import REUSE_FROM walker_model)
add_dependencies(test_urdf_import walker)  # runs the CLI
walker_test(test_robot LIBS walker_model)  # and walker_controller, through walker_morphology
target_precompile_headers(test_robot REUSE_FROM walker_model)

# controller/
walker_test(test_pss LIBS walker_controller)
walker_test(test_laws LIBS walker_controller walker_alloc_count)
walker_test(test_host LIBS walker_verification)
target_precompile_headers(test_host REUSE_FROM walker_model)

# verification/
walker_test(test_checks LIBS walker_verification)
target_precompile_headers(test_checks REUSE_FROM walker_model)
walker_test(test_report LIBS walker_verification)
walker_test(test_runner LIBS walker_verification)
target_precompile_headers(test_runner REUSE_FROM walker_model)
walker_test(test_gait LIBS walker_controller walker_morphology)
walker_test(test_sensors LIBS walker_controller)

# The pure core (controller/ outside controller/simbody/) includes no model/ and no Simbody
# header; the check rejects a file that does.
add_test(NAME core_includes_no_model_or_simbody
         COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/controller
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
add_test(NAME core_include_check_rejects_a_model_include
         COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/data/layers_bad
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
set_tests_properties(core_include_check_rejects_a_model_include PROPERTIES WILL_FAIL TRUE)

# The default build type (none given) is optimised and keeps NDEBUG off; a user's own
# Release flags are kept, but for -DNDEBUG (a configure of this tree into a scratch dir).
add_test(NAME default_build_type_keeps_ndebug_off
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/default-build-test
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckDefaultBuild.cmake)
