# cmake -DROOT=<source tree> -P CheckLayers.cmake
# The layers (docs/dev.md, "Layers"): every C++ file under ROOT belongs to the folder of the
# table below whose path is the longest prefix of its own, and may include the headers of
# its own folder and of the folders its row allows, nothing else.  Two rows are not folders:
# `simbody` (<Simbody.h>, <SimTK...>, <simbody/...>) and `eigen` (<Eigen/...>), so that a pure
# layer's row says it has neither.  Fails naming every file and line that breaks the table,
# a file in a folder without a row, and an include of a project folder without one.
# A header that says of itself "no Simbody" (report.hpp, gas.hpp, ...: pure headers in
# folders that also hold Simbody ones) must not reach Simbody through the tree's headers
# either: the check follows its includes and names the chain.
# Top-level folders holding a CMakeCache.txt (build trees) and hidden ones are skipped.
cmake_minimum_required(VERSION 3.18)
if(NOT ROOT)
  message(FATAL_ERROR "CheckLayers.cmake: pass -DROOT=<source tree>")
endif()

# The table, lowest layer first: a folder, then what it may include besides itself.
set(libs io core controller system controller/simbody model model/simbody verification)
set(allowed_io "")
set(allowed_core io)                                       # pure: no Eigen, no Simbody
set(allowed_controller core eigen)                         # pure: no Simbody
set(allowed_system core simbody)                           # no law, no morphology
set(allowed_controller/simbody core controller system eigen simbody)  # no morphology
set(allowed_model io core controller eigen)                # pure: no Simbody
set(allowed_model/simbody core controller model system eigen simbody)
set(allowed_verification io core controller system controller/simbody model model/simbody
    eigen simbody)
set(allowed_apps ${libs} eigen simbody)
set(allowed_tests/support ${libs} eigen simbody)  # what the tests share
set(allowed_benchmarks ${libs} apps tests/support eigen simbody)
set(allowed_python ${libs} eigen simbody)
set(allowed_fuzz ${libs} eigen simbody)
set(allowed_examples ${libs} eigen simbody)
set(allowed_tests ${libs} apps tests/support eigen simbody)
set(folders ${libs} apps tests/support benchmarks python fuzz examples tests)

# The folder (a row of the table) that holds a path relative to ROOT, or "" when none does.
function(layer_of path out)
  get_filename_component(dir "${path}" DIRECTORY)
  set(best "")
  string(LENGTH "" best_length)
  foreach(l ${folders})
    string(LENGTH "${l}" n)
    if((dir STREQUAL l OR dir MATCHES "^${l}/") AND n GREATER best_length)
      set(best "${l}")
      set(best_length ${n})
    endif()
  endforeach()
  set(${out} "${best}" PARENT_SCOPE)
endfunction()

file(GLOB tops RELATIVE "${ROOT}" "${ROOT}/*")
set(files "")
foreach(top ${tops})
  if(top MATCHES "^\\." OR EXISTS "${ROOT}/${top}/CMakeCache.txt")
    continue()
  endif()
  if(IS_DIRECTORY "${ROOT}/${top}")
    file(GLOB_RECURSE found RELATIVE "${ROOT}" "${ROOT}/${top}/*.cpp" "${ROOT}/${top}/*.hpp"
         "${ROOT}/${top}/*.h")
    list(APPEND files ${found})
  elseif(top MATCHES "\\.(cpp|hpp|h)$")
    list(APPEND files "${top}")
  endif()
endforeach()
list(SORT files)

set(found "")
set(checked 0)
foreach(f ${files})
  layer_of("${f}" from)
  if(NOT from)
    string(APPEND found "\n  ${f}: its folder has no row in the layer table (cmake/CheckLayers.cmake)")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  file(READ "${ROOT}/${f}" content)
  set(walker_includes_${f} "")
  set(simbody_at_${f} "")
  if(f MATCHES "\\.(hpp|h)$" AND content MATCHES "no Simbody")
    list(APPEND says_pure "${f}")
  endif()
  set(line 1)  # the line at the start of `content`
  while(TRUE)
    string(REGEX MATCH "(^|\n)[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"\n]*)[>\"]" m "${content}")
    if(NOT m)
      break()
    endif()
    set(target "${CMAKE_MATCH_2}")
    string(FIND "${content}" "${m}" at)
    string(SUBSTRING "${content}" 0 ${at} before)
    string(REGEX REPLACE "[^\n]" "" newlines "${before}${m}")
    string(LENGTH "${newlines}" n)
    if(NOT m MATCHES "^\n")
      set(here ${line})        # the first line of the file
    else()
      math(EXPR here "${line} + ${n}")
    endif()
    math(EXPR line "${line} + ${n}")
    string(LENGTH "${before}${m}" consumed)
    string(SUBSTRING "${content}" ${consumed} -1 content)
    string(STRIP "${m}" text)

    set(to "")
    if(target MATCHES "^walker/(.*)$")
      list(APPEND walker_includes_${f} "${CMAKE_MATCH_1}")
      layer_of("${CMAKE_MATCH_1}" to)
      if(NOT to)
        string(APPEND found "\n  ${f}:${here}: ${text}: no layer holds this folder")
        continue()
      endif()
    elseif(target MATCHES "^(Simbody|SimTK|simbody/)")
      set(to simbody)
      if(NOT simbody_at_${f})
        set(simbody_at_${f} "${f}:${here}")
      endif()
    elseif(target MATCHES "^Eigen/")
      set(to eigen)
    endif()
    if(to AND NOT to STREQUAL from AND NOT to IN_LIST allowed_${from})
      string(REPLACE ";" " " may "${allowed_${from}}")
      string(APPEND found "\n  ${f}:${here}: ${text}: ${from}/ may not include ${to}"
             " (it may include: ${may})")
    endif()
  endwhile()
endforeach()
# The headers that say "no Simbody": a breadth-first walk of their includes in the tree.
foreach(start ${says_pure})
  set(queue "${start}")
  set(seen "${start}")
  set(via_${start} "${start}")
  while(queue)
    list(POP_FRONT queue h)
    if(simbody_at_${h})
      string(APPEND found "\n  ${start}: says \"no Simbody\" but includes it: ${via_${h}} (${simbody_at_${h}})")
      break()
    endif()
    foreach(next ${walker_includes_${h}})
      if(NOT next IN_LIST seen AND EXISTS "${ROOT}/${next}")
        list(APPEND seen "${next}")
        list(APPEND queue "${next}")
        set(via_${next} "${via_${h}} -> ${next}")
      endif()
    endforeach()
  endwhile()
endforeach()

if(found)
  message(FATAL_ERROR "the layering of ${ROOT} is broken (cmake/CheckLayers.cmake):${found}")
endif()
message(STATUS "${ROOT}: ${checked} files, every include within the layer table")
