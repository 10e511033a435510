# The figures, the animation and the progress line (a library the CLI and the tests
# share), and the thin command-line front end over it.
#
# walker animate inlines three.js and its OrbitControls (Debian: libjs-three) into every
# page it writes, so that the page needs no network; they are embedded at build time.
find_file(WALKER_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH
          REQUIRED DOC "three.js (Debian: libjs-three), inlined into walker animate's pages")
find_file(WALKER_ORBIT_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls
          NO_DEFAULT_PATH REQUIRED DOC "three.js OrbitControls (Debian: libjs-three)")
set(_assets ${CMAKE_CURRENT_BINARY_DIR}/animate_assets.cpp)
add_custom_command(OUTPUT ${_assets}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_assets} -DNAMESPACE=walker::apps::assets
          "-DITEMS=page_html=${CMAKE_CURRENT_SOURCE_DIR}/animate_page.html,three_js=${WALKER_THREE_JS},orbit_js=${WALKER_ORBIT_JS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS animate_page.html ${WALKER_THREE_JS} ${WALKER_ORBIT_JS}
          ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding three.js and the animation page")
set_source_files_properties(${_assets} PROPERTIES SKIP_PRECOMPILE_HEADERS ON SKIP_UNITY_BUILD_INCLUSION ON)

add_library(walker_apps STATIC csv.cpp plot.cpp animate.cpp progress.cpp stability.cpp plugins.cpp
            simulate.cpp model_commands.cpp ${_assets})
walker_layer(walker_apps apps)
target_link_libraries(walker_apps PUBLIC walker_verification ${CMAKE_DL_LIBS})
target_precompile_headers(walker_apps REUSE_FROM walker_model)
walker_unity(walker_apps)

# The command line: main (walker.cpp) and each command's options and run (cli_*.cpp).
# Compiled once, into walker and (-DWALKER_COVERAGE=ON) walker-cov.
add_library(walker_cli OBJECT walker.cpp cli_common.cpp cli_simulate.cpp cli_verify.cpp
            cli_model.cpp cli_figures.cpp)
target_link_libraries(walker_cli PUBLIC walker_apps CLI11::CLI11)
target_compile_definitions(walker_cli PRIVATE WALKER_PROJECT_VERSION="${PROJECT_VERSION}")
target_precompile_headers(walker_cli REUSE_FROM walker_model)
walker_unity(walker_cli)
add_executable(walker $<TARGET_OBJECTS:walker_cli>)
target_link_libraries(walker PRIVATE walker_apps CLI11::CLI11)

# -DWALKER_COVERAGE=ON: walker-cov, `walker` with the law core instrumented for gcov
# (controller/CMakeLists.txt; tools/coverage.sh runs the ci suite with it).  Its core objects
# come first, so the linker takes nothing of walker_controller and walker_host.
if(WALKER_COVERAGE)
  add_executable(walker_cov EXCLUDE_FROM_ALL $<TARGET_OBJECTS:walker_core_cov>
                 $<TARGET_OBJECTS:walker_cli>)
  target_link_libraries(walker_cov PRIVATE walker_apps CLI11::CLI11)
  target_link_options(walker_cov PRIVATE --coverage)
  set_target_properties(walker_cov PROPERTIES OUTPUT_NAME walker-cov)
endif()
