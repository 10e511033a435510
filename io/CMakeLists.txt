# Safe file input, atomic checked output, running programs without a shell, and gnuplot.
# No dependency beyond the C++ and POSIX libraries: every other library may use it.
add_library(walker_io STATIC files.cpp process.cpp gnuplot.cpp)
walker_layer(walker_io io)
walker_export(walker_io io)
