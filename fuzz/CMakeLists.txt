# libFuzzer harnesses of the loaders (configure with CC=clang CXX=clang++
# -DWALKER_BUILD_FUZZERS=ON, usually with -DWALKER_SANITIZE=ON; docs/dev.md).  Each has
# a CTest test, label "fuzz", that runs its seeds and then fuzzes for
# WALKER_FUZZ_SECONDS (fuzz/run_fuzzer.sh).
set(WALKER_FUZZ_SECONDS 20 CACHE STRING "How long each fuzz test fuzzes [s]")

function(walker_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS;SEEDS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(walker_verification IN_LIST F_LIBS)  # Simbody headers: share the precompiled one
    target_precompile_headers(${name} REUSE_FROM walker_model)
  endif()
  add_test(NAME ${name}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}>
                   ${WALKER_FUZZ_SECONDS} ${F_SEEDS}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 900)
  set_property(GLOBAL APPEND PROPERTY WALKER_FUZZ_TARGETS ${name})
endfunction()

walker_fuzzer(fuzz_morphology LIBS walker_morphology
              SEEDS ${PROJECT_SOURCE_DIR}/model/presets)
walker_fuzzer(fuzz_controller_file LIBS walker_verification
              SEEDS ${PROJECT_SOURCE_DIR}/controller/configs ${CMAKE_CURRENT_SOURCE_DIR}/seeds/controller)
walker_fuzzer(fuzz_suite LIBS walker_verification
              SEEDS ${PROJECT_SOURCE_DIR}/verification/suites)
walker_fuzzer(fuzz_trial_rows LIBS walker_verification
              SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/rows)
walker_fuzzer(fuzz_urdf LIBS walker_morphology
              SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/urdf)
walker_fuzzer(fuzz_robot_file LIBS walker_morphology
              SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/robot)

get_property(_fuzzers GLOBAL PROPERTY WALKER_FUZZ_TARGETS)
add_custom_target(walker_fuzzers DEPENDS ${_fuzzers})
