// Loading plugins (controller/plugin.hpp): `walker --plugin PATH.so <command>`.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <walker/controller/laws.hpp>

namespace walker::apps {

/// A plugin that failed to load or to register its laws; the message names the file.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A plugin loaded, and the laws it registered.
struct LoadedPlugin {
  std::string path, name, version;
  std::vector<control::LawId> laws;
};

/// Opens the shared library at `path` (dlopen, all symbols resolved now), checks that it is
/// a walker plugin built for this walker (its fingerprint), and runs its registration: its
/// laws join the law table, each with the origin "registered by plugin NAME VERSION
/// (PATH)".  The library stays loaded for the life of the process.  Throws PluginError:
/// not a file or not loadable (the loader's message), not a walker plugin, built for
/// another walker (which field differs, both values), a name that is not a safe name, a
/// registration that fails (registerLaw's message), or one that registers no law.
LoadedPlugin loadPlugin(const std::string& path);

}  // namespace walker::apps
