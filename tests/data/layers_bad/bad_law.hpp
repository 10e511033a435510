// A file that breaks the layering on purpose: tests/CMakeLists.txt checks that
// cmake/CheckLayers.cmake rejects it.
#pragma once
#include <walker/model/morphology.hpp>
