# Safe file input, atomic checked output, and running programs without a shell.
# No dependency beyond the C++ and POSIX libraries: every other library may use it.
add_library(walker_io STATIC files.cpp process.cpp)
target_include_directories(walker_io PUBLIC ${PROJECT_SOURCE_DIR})
