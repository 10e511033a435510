# The Python module `walker` (pybind11 from Debian's pybind11-dev): walker/__init__.py and
# the compiled walker/_walker*.so, assembled in the build tree as ${PROJECT_BINARY_DIR}/python
# (PYTHONPATH=build/python) and installed under the prefix's Python site directory.
# Debian's interpreter (numpy and pytest are its packages), not another python3 on PATH.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(walker_python MODULE walker_module.cpp)
target_link_libraries(walker_python PRIVATE walker_verification)
target_precompile_headers(walker_python REUSE_FROM walker_model)
set(walker_python_dir ${PROJECT_BINARY_DIR}/python/walker)
set_target_properties(walker_python PROPERTIES OUTPUT_NAME _walker
                      LIBRARY_OUTPUT_DIRECTORY ${walker_python_dir})
configure_file(walker/__init__.py ${walker_python_dir}/__init__.py COPYONLY)

# Installed beside the interpreter's own packages under the prefix (lib/python3/dist-packages
# on Debian: PYTHONPATH=P/lib/python3/dist-packages for another prefix).
set(WALKER_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "where `cmake --install` puts the Python module, relative to the prefix")
install(TARGETS walker_python LIBRARY DESTINATION ${WALKER_PYTHON_INSTALL_DIR}/walker)
install(FILES walker/__init__.py DESTINATION ${WALKER_PYTHON_INSTALL_DIR}/walker)

# The module's tests (pytest from Debian's python3-pytest) on the build tree's module.
if(WALKER_BUILD_TESTS)
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES LABELS python TIMEOUT 300
                       ENVIRONMENT PYTHONPATH=${PROJECT_BINARY_DIR}/python)
endif()
