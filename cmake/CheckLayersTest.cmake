# cmake -DSOURCE_DIR=<source tree> -DWORK_DIR=<scratch> -P CheckLayersTest.cmake
# Shows that cmake/CheckLayers.cmake can fail: it copies the tree's C++ files into WORK_DIR,
# checks that the copy passes, then breaks it one include at a time and checks that the
# check fails naming the file, the line and the edge:
#  (a) the host (controller/simbody/) including the walker's model again, the cycle that
#      tied the host to the morphology library;
#  (b) <Simbody.h> in a pure header (core/);
#  (c) a C++ file in a folder the table has no row for;
#  (d) a header that says "no Simbody" (verification/checks/gas.hpp) reaching it through an edge
#      the table allows (the host's header), as report.hpp once did through checks.hpp;
#  (e) a stage of verification/ including a later one (the simulation including the checks,
#      as the recorder once did for check 13's limits).
# The tree itself is checked by the test layers_follow_the_table (tests/CMakeLists.txt).
cmake_minimum_required(VERSION 3.18)
foreach(var SOURCE_DIR WORK_DIR)
  if(NOT ${var})
    message(FATAL_ERROR "CheckLayersTest.cmake: pass -D${var}=...")
  endif()
endforeach()
set(check ${CMAKE_CURRENT_LIST_DIR}/CheckLayers.cmake)
set(tree ${WORK_DIR}/tree)
file(REMOVE_RECURSE ${WORK_DIR})
file(GLOB tops RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/*")
foreach(top ${tops})
  if(IS_DIRECTORY "${SOURCE_DIR}/${top}" AND NOT top MATCHES "^\\."
     AND NOT EXISTS "${SOURCE_DIR}/${top}/CMakeCache.txt")
    file(COPY "${SOURCE_DIR}/${top}" DESTINATION ${tree} FILES_MATCHING
         PATTERN "*.cpp" PATTERN "*.hpp" PATTERN "*.h")
  endif()
endforeach()

function(run_check expect_pass what out)
  execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${tree} -P ${check}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(expect_pass AND NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: the check failed on a clean copy:\n${o}${e}")
  elseif(NOT expect_pass AND rc EQUAL 0)
    message(FATAL_ERROR "${what}: the check passed:\n${o}${e}")
  endif()
  message(STATUS "${what}:\n${o}${e}")
  set(${out} "${o}${e}" PARENT_SCOPE)
endfunction()

# Inserts `line` into `file` (relative to the tree) before the first line that starts with
# `anchor`; sets `at` to the inserted line's number and `saved` to the original text.
function(insert_before file anchor line at saved)
  file(READ ${tree}/${file} text)
  string(FIND "${text}" "\n${anchor}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "${file}: no line starting with '${anchor}'")
  endif()
  math(EXPR pos "${pos} + 1")
  string(SUBSTRING "${text}" 0 ${pos} head)
  string(SUBSTRING "${text}" ${pos} -1 tail)
  string(REGEX REPLACE "[^\n]" "" newlines "${head}")
  string(LENGTH "${newlines}" n)
  math(EXPR n "${n} + 1")
  file(WRITE ${tree}/${file} "${head}${line}\n${tail}")
  set(${at} ${n} PARENT_SCOPE)
  set(${saved} "${text}" PARENT_SCOPE)
endfunction()

function(expect_named out needle what)
  string(FIND "${out}" "${needle}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "${what}: the check's message does not say '${needle}':\n${out}")
  endif()
endfunction()

run_check(TRUE "the clean copy" out)

# (a) The host includes the walker's model (and with it the morphology).
insert_before(controller/simbody/host.hpp "namespace walker::host"
              "#include <walker/model/simbody/walker_model.hpp>" at saved)
run_check(FALSE "(a) a model/ include in the host" out)
expect_named("${out}" "controller/simbody/host.hpp:${at}: #include <walker/model/simbody/walker_model.hpp>: controller/simbody/ may not include model/simbody" "(a)")
file(WRITE ${tree}/controller/simbody/host.hpp "${saved}")

# (b) Simbody in a pure header.
insert_before(core/ledger.hpp "namespace walker::host" "#include <Simbody.h>" at saved)
run_check(FALSE "(b) <Simbody.h> in a pure header" out)
expect_named("${out}" "core/ledger.hpp:${at}: #include <Simbody.h>: core/ may not include simbody" "(b)")
file(WRITE ${tree}/core/ledger.hpp "${saved}")

# (a') The morphology in the host's source, (c) a folder without a row and (d) Simbody
# reached from a pure header, in one run: each is named.
insert_before(controller/simbody/host.cpp "namespace walker::host"
              "#include <walker/model/morphology.hpp>" at saved)
file(WRITE ${tree}/newlayer/thing.hpp "#pragma once\n")
insert_before(verification/checks/gas.hpp "namespace walker::verify"
              "#include <walker/controller/simbody/host.hpp>" gas_at gas_saved)
run_check(FALSE "(a') a morphology include in the host's source, (c) a folder without a row, (d) a pure header reaching Simbody" out)
expect_named("${out}" "controller/simbody/host.cpp:${at}: #include <walker/model/morphology.hpp>: controller/simbody/ may not include model" "(a')")
expect_named("${out}" "newlayer/thing.hpp: its folder has no row in the layer table" "(c)")
expect_named("${out}" "verification/checks/gas.hpp: says \"no Simbody\" but includes it: verification/checks/gas.hpp -> controller/simbody/host.hpp (controller/simbody/host.hpp:" "(d)")
file(WRITE ${tree}/controller/simbody/host.cpp "${saved}")
file(REMOVE_RECURSE ${tree}/newlayer)
file(WRITE ${tree}/verification/checks/gas.hpp "${gas_saved}")

# (e) A verification stage including a later stage: the simulation including the checks.
insert_before(verification/simulation/sample.hpp "namespace walker::sim"
              "#include <walker/verification/checks/checks.hpp>" at saved)
run_check(FALSE "(e) a verification stage including a later one" out)
expect_named("${out}" "verification/simulation/sample.hpp:${at}: #include <walker/verification/checks/checks.hpp>: verification/simulation/ may not include verification/checks" "(e)")
file(WRITE ${tree}/verification/simulation/sample.hpp "${saved}")
run_check(TRUE "the copy put back" out)
