// Laws in a shared library: a plugin that `walker --plugin PATH.so <command>` loads, so that
// simulate, verify and verify merge run a law of your own without a program of your own.
//
// A plugin is one C++ file built as a shared library (CMake: add_library(my_law MODULE ...)
// linked to walker::control), with the law's functions and one WALKER_PLUGIN block that
// registers them:
//
//   #include <walker/controller/plugin.hpp>
//   WALKER_PLUGIN("my_law", "1.0") {
//     host.registerLaw("my_law", info, evaluate, reference);
//   }
//
// or, for a law written as a law file (controller/laws/law_file.hpp, WALKER_DEFINE_LAW),
// its whole row, with its state, help text and outputs (its CSV columns):
//
//     host.registerLaw(lawDefinition_my_law());
//
// The host program passes its law table in (`host`): register only through it.  The
// plugin has its own copy of walker::control's pure functions (jointPd, applyPss, ...),
// which is as good as the host's, but not of its table: control::registerLaw called in a
// plugin registers into the plugin's own copy, which the host never sees.
//
// The ABI: a plugin must be built against the same walker version, with the same layout
// of the law's records (LawInfo, LawParams, Measurement, LawState, Evaluation,
// LawDefinition) and the same
// C++ standard library ABI as the host.  The host checks a fingerprint of all of these
// before it calls the plugin, and refuses a plugin built otherwise, naming the difference.
#pragma once

#include <cstddef>
#include <string>

#include <walker/controller/law_table.hpp>
#include <walker/controller/laws/law_file.hpp>
#include <walker/controller/version.hpp>

namespace walker::control {

/// Bumped whenever the plugin interface changes in a way the record sizes do not show.
/// 2: PluginHost registers a law file's row (LawDefinition) too.
constexpr int kPluginInterface = 2;

/// What a plugin and its host must agree on (see the top of this file).
struct PluginFingerprint {
  int interface = kPluginInterface;
  char version[32] = WALKER_CONTROL_VERSION;
  int cxx11_abi =
#ifdef _GLIBCXX_USE_CXX11_ABI
      _GLIBCXX_USE_CXX11_ABI;
#else
      -1;
#endif
  std::size_t law_info = sizeof(LawInfo), law_params = sizeof(LawParams),
              measurement = sizeof(Measurement), law_state = sizeof(LawState),
              evaluation = sizeof(Evaluation), entry = sizeof(EvaluateFunction),
              law_definition = sizeof(LawDefinition);
};

/// The host's side, handed to the plugin's registration function.
class PluginHost {
 public:
  using Register = LawId (*)(const std::string& name, const LawInfo& info,
                             EvaluateFunction evaluate, ReferenceFunction reference);
  using RegisterDefinition = LawId (*)(const LawDefinition& definition);
  PluginHost(Register r, RegisterDefinition d) : register_(r), register_definition_(d) {}
  /// Registers a law in the host's table: control::registerLaw's contract, and its errors.
  LawId registerLaw(const std::string& name, const LawInfo& info, EvaluateFunction evaluate,
                    ReferenceFunction reference = {}) const {
    return register_(name, info, std::move(evaluate), std::move(reference));
  }
  /// Registers a law file's row in the host's table: control::registerLaw(definition)'s
  /// contract, and its errors.
  LawId registerLaw(const LawDefinition& definition) const { return register_definition_(definition); }

 private:
  Register register_;
  RegisterDefinition register_definition_;
};

}  // namespace walker::control

/// Defines a plugin named NAME (a safe name) at VERSION (free text, at most 64 characters);
/// the block that follows is its registration, with `host` (a const PluginHost&) in scope.
#define WALKER_PLUGIN(NAME, VERSION)                                                        \
  static void walker_plugin_body(const ::walker::control::PluginHost& host);                \
  extern "C" __attribute__((visibility("default"))) void walker_plugin_fingerprint(        \
      ::walker::control::PluginFingerprint* out) {                                          \
    *out = ::walker::control::PluginFingerprint{};                                          \
  }                                                                                         \
  extern "C" __attribute__((visibility("default"))) const char* walker_plugin_name() {      \
    return NAME;                                                                            \
  }                                                                                         \
  extern "C" __attribute__((visibility("default"))) const char* walker_plugin_version() {   \
    return VERSION;                                                                         \
  }                                                                                         \
  extern "C" __attribute__((visibility("default"))) void walker_plugin_register(            \
      const ::walker::control::PluginHost* host) {                                          \
    walker_plugin_body(*host);                                                              \
  }                                                                                         \
  static void walker_plugin_body(const ::walker::control::PluginHost& host)
