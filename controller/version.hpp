// The project's version, written in this one place: the top-level CMakeLists.txt reads it
// for project(), and a plugin's fingerprint (controller/plugin.hpp) carries it.
#pragma once

#ifndef WALKER_CONTROL_VERSION  // defined first only by a test's plugin "of another version"
#define WALKER_CONTROL_VERSION "0.1.0"
#endif
