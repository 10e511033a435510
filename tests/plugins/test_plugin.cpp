// Plugins that go wrong, one per TEST_PLUGIN_VARIANT, for tests/test_plugins.cpp: each must
// be refused with a message naming the file and what is wrong.
#if TEST_PLUGIN_VARIANT == 1  // built for another walker version
#undef WALKER_CONTROL_VERSION
#define WALKER_CONTROL_VERSION "0.0.0-other"
#endif

#include <stdexcept>

#include <walker/controller/plugin.hpp>

namespace control = walker::control;

namespace {
[[maybe_unused]] void zero(const control::LawParams&, const control::Measurement&, const control::LawState&,
          control::Evaluation&) {}
[[maybe_unused]] control::LawInfo info() {
  control::LawInfo i;
  i.model_free = true;
  i.kind = "test";
  i.sigma = "0";
  i.terms = "(none)";
  i.claim.literal = "dQ <= W_c";
  i.claim.accounted = "dQ <= W_c";
  return i;
}
}  // namespace

#if TEST_PLUGIN_VARIANT == 0  // not a plugin: a library without the entry points
extern "C" int not_a_walker_plugin() { return 0; }
#elif TEST_PLUGIN_VARIANT == 1
WALKER_PLUGIN("other_version", "1.0") { host.registerLaw("other_version_law", info(), zero); }
#elif TEST_PLUGIN_VARIANT == 2  // a law that registerLaw refuses
WALKER_PLUGIN("bad_law", "1.0") { host.registerLaw("bad name", info(), zero); }
#elif TEST_PLUGIN_VARIANT == 3  // registers nothing
WALKER_PLUGIN("no_law", "1.0") {}
#elif TEST_PLUGIN_VARIANT == 4  // its registration throws
WALKER_PLUGIN("throws", "1.0") { throw std::runtime_error("cannot find its configuration"); }
#elif TEST_PLUGIN_VARIANT == 5  // a name that is not a safe name
WALKER_PLUGIN("../evil", "1.0") { host.registerLaw("evil_law", info(), zero); }
#endif
