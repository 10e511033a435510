// A plugin: the damped-gravity law (damped_gravity.hpp) as the law my_law, for the walker
// command itself, with no program of your own:
//   walker --plugin build/examples/libmy_law.so simulate --law my_law --duration 1
//   walker --plugin build/examples/libmy_law.so verify --suite ci --laws my_law
// Built as a shared library (CMake: add_library(my_law MODULE my_law.cpp) linked to
// walker::control); its rows say "registered by plugin my_law 1.0 (PATH)".
#include "damped_gravity.hpp"

#include <walker/controller/plugin.hpp>

WALKER_PLUGIN("my_law", "1.0") {
  host.registerLaw("my_law", damped_gravity::info(), damped_gravity::evaluate,
                   damped_gravity::reference);
}
