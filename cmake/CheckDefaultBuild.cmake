# cmake -DSOURCE_DIR=<the project> -DWORK_DIR=<scratch> -P CheckDefaultBuild.cmake
# Configures the project twice into scratch trees (no build): with no build type, the
# compile commands must be Release's -O2 without NDEBUG; with the user's own Release flags
# "-O1 -DNDEBUG", they must be -O1 without NDEBUG (the flags are defaults, not forced, and
# NDEBUG is always removed: the Simbody ABI).
foreach(var SOURCE_DIR WORK_DIR)
  if(NOT ${var})
    message(FATAL_ERROR "CheckDefaultBuild.cmake: pass -D${var}=...")
  endif()
endforeach()

function(check label expected_opt)
  set(dir ${WORK_DIR}/${label})
  file(REMOVE_RECURSE ${dir})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${dir} ${ARGN}
                          -DWALKER_BUILD_TESTS=OFF -DWALKER_BUILD_BENCHMARKS=OFF
                          -DWALKER_BUILD_EXAMPLES=OFF
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${label}: configure failed:\n${out}${err}")
  endif()
  file(READ ${dir}/compile_commands.json commands)
  string(REGEX MATCH "\"command\": \"[^\"]*walker_model.cpp[^\"]*\"" model_cmd "${commands}")
  if(NOT model_cmd)
    message(FATAL_ERROR "${label}: no compile command for walker_model.cpp")
  endif()
  if(model_cmd MATCHES "-DNDEBUG" AND NOT model_cmd MATCHES "-UNDEBUG")
    message(FATAL_ERROR "${label}: NDEBUG is defined: ${model_cmd}")
  endif()
  if(commands MATCHES "-DNDEBUG")
    message(FATAL_ERROR "${label}: some compile command defines NDEBUG")
  endif()
  if(NOT model_cmd MATCHES " ${expected_opt} ")
    message(FATAL_ERROR "${label}: expected ${expected_opt}: ${model_cmd}")
  endif()
  file(STRINGS ${dir}/CMakeCache.txt type REGEX "^CMAKE_BUILD_TYPE:")
  message(STATUS "${label}: ${type}; walker_model.cpp is compiled with ${expected_opt}, without NDEBUG")
  file(REMOVE_RECURSE ${dir})
endfunction()

check(default -O2)
check(user-flags -O1 "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG")
