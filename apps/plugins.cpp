#include <walker/apps/plugins.hpp>

#include <dlfcn.h>
#include <sys/stat.h>

#include <cstring>
#include <mutex>

#include <walker/controller/plugin.hpp>

namespace walker::apps {

namespace {

// The plugin being loaded: the host's registration callback gives its laws this origin.
std::mutex g_loading;
std::string g_origin;
std::vector<control::LawId>* g_registered = nullptr;

control::LawId registerForPlugin(const std::string& name, const control::LawInfo& info,
                                 control::EvaluateFunction evaluate,
                                 control::ReferenceFunction reference) {
  const control::LawId id =
      control::registerLaw(name, info, std::move(evaluate), std::move(reference), g_origin);
  if (g_registered) g_registered->push_back(id);
  return id;
}

control::LawId registerDefinitionForPlugin(const control::LawDefinition& definition) {
  const control::LawId id = control::registerLaw(definition, g_origin);
  if (g_registered) g_registered->push_back(id);
  return id;
}

template <class T>
void compare(const std::string& path, const char* field, const T& plugin, const T& host) {
  if (plugin != host)
    throw PluginError("--plugin " + path + ": built for another walker: " + field + " " +
                      std::to_string(plugin) + " in the plugin, " + std::to_string(host) +
                      " here (rebuild the plugin against this walker's installed package)");
}

}  // namespace

LoadedPlugin loadPlugin(const std::string& path) {
  const std::string where = "--plugin " + path + ": ";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw PluginError(where + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw PluginError(where + "not a regular file");
  // A path without a slash would be searched for in the library path: say where it is.
  const std::string open_path = path.find('/') == std::string::npos ? "./" + path : path;
  void* handle = ::dlopen(open_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = ::dlerror();
    throw PluginError(where + "cannot load it: " + (e ? e : "unknown error"));
  }
  auto symbol = [&](const char* name) {
    void* p = ::dlsym(handle, name);
    if (!p) {
      ::dlclose(handle);
      throw PluginError(where + "not a walker plugin: it has no " + name +
                        " (define its laws in a WALKER_PLUGIN block, controller/plugin.hpp)");
    }
    return p;
  };
  using Fingerprint = void (*)(control::PluginFingerprint*);
  using Text = const char* (*)();
  using Register = void (*)(const control::PluginHost*);
  const auto fingerprint = reinterpret_cast<Fingerprint>(symbol("walker_plugin_fingerprint"));
  const auto name_of = reinterpret_cast<Text>(symbol("walker_plugin_name"));
  const auto version_of = reinterpret_cast<Text>(symbol("walker_plugin_version"));
  const auto registration = reinterpret_cast<Register>(symbol("walker_plugin_register"));

  control::PluginFingerprint theirs, ours;
  // Zeroed, not our defaults: a plugin that fills in nothing must not match.
  std::memset(static_cast<void*>(&theirs), 0, sizeof theirs);
  fingerprint(&theirs);
  theirs.version[sizeof theirs.version - 1] = '\0';
  try {
    compare(path, "the plugin interface", theirs.interface, ours.interface);
    if (std::strcmp(theirs.version, ours.version) != 0)
      throw PluginError(where + "built for another walker: version " + theirs.version +
                        " in the plugin, " + ours.version +
                        " here (rebuild the plugin against this walker's installed package)");
    compare(path, "the C++ library ABI (_GLIBCXX_USE_CXX11_ABI)", theirs.cxx11_abi, ours.cxx11_abi);
    compare(path, "sizeof(LawInfo)", theirs.law_info, ours.law_info);
    compare(path, "sizeof(LawParams)", theirs.law_params, ours.law_params);
    compare(path, "sizeof(Measurement)", theirs.measurement, ours.measurement);
    compare(path, "sizeof(LawState)", theirs.law_state, ours.law_state);
    compare(path, "sizeof(Evaluation)", theirs.evaluation, ours.evaluation);
    compare(path, "sizeof(EvaluateFunction)", theirs.entry, ours.entry);
    compare(path, "sizeof(LawDefinition)", theirs.law_definition, ours.law_definition);
  } catch (...) {
    ::dlclose(handle);
    throw;
  }
  LoadedPlugin loaded;
  loaded.path = path;
  loaded.name = name_of() ? name_of() : "";
  loaded.version = version_of() ? version_of() : "";
  if (!isSafeName(loaded.name))
    throw PluginError(where + "its name '" + loaded.name.substr(0, 80) +
                      "' is not a safe name (" + kSafeNameRule + ")");
  if (loaded.version.empty() || loaded.version.size() > 64 ||
      loaded.version.find_first_of("\n\r\"\\<>") != std::string::npos)
    throw PluginError(where + "its version must be 1 to 64 characters without quotes, "
                              "backslashes, angle brackets or line breaks");
  // From here on the library stays loaded: a law it registered points into its code.
  std::lock_guard<std::mutex> lock(g_loading);
  g_origin = "registered by plugin " + loaded.name + " " + loaded.version + " (" + path + ")";
  g_registered = &loaded.laws;
  const control::PluginHost host(&registerForPlugin, &registerDefinitionForPlugin);
  try {
    registration(&host);
  } catch (const std::exception& e) {
    g_registered = nullptr;
    throw PluginError(where + "plugin " + loaded.name + " failed to register its laws: " + e.what());
  }
  g_registered = nullptr;
  if (loaded.laws.empty())
    throw PluginError(where + "plugin " + loaded.name + " registered no law");
  return loaded;
}

}  // namespace walker::apps
