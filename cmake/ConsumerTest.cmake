# cmake -DBUILD_DIR=<this build> -DSOURCE_DIR=<examples/consumer> -DWORK_DIR=<scratch>
#       -P ConsumerTest.cmake
# Installs the build into WORK_DIR/prefix, then configures examples/consumer against that
# prefix alone in a fresh WORK_DIR/build (a Release build: the consumer's own flags carry
# -DNDEBUG, which walker::simtk undoes), builds it and runs its programs.
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT ${var})
    message(FATAL_ERROR "ConsumerTest.cmake: pass -D${var}=...")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${what}:\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (status ${rc})")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
run("configure the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run("build the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("run the pure-law consumer" ${WORK_DIR}/build/pure_law)
run("run the Simbody consumer" ${WORK_DIR}/build/stand)
run("run the hand-built robot" ${WORK_DIR}/build/legged_by_hand)
run("run your own law through a suite" ${WORK_DIR}/build/own_law ${WORK_DIR}/own-law-out)
run("run the consumer's plugin in the installed walker" ${WORK_DIR}/prefix/bin/walker
    --plugin ${WORK_DIR}/build/libmy_law.so simulate --law my_law --duration 0.2)
