// Morphology: the compiled-in presets (model/presets/, embedded at configure time), and
// loadMorphology (a preset's name or a file).
#include <walker/model/morphology.hpp>

#include <walker/core/json_reader.hpp>
#include <walker/model/json_model.hpp>
#include <walker/model/morphology_internal.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace walker::model {

namespace {

using json::text;
using namespace detail;

const std::string* findPreset(const std::string& name) {
  for (const auto& [n, json] : detail::embeddedPresets())
    if (n == name) return &json;
  return nullptr;
}

const std::string& presetText(const std::string& name) {
  if (const std::string* json = findPreset(name)) return *json;
  throw std::invalid_argument("unknown morphology preset " + text(name) +
                              " (known: " + joinQuoted(presetNames()) + ")");
}

}  // namespace

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const auto& preset : detail::embeddedPresets()) names.push_back(preset.first);
  return names;
}

Morphology preset(const std::string& name) {
  return parseMorphology(presetText(name), "preset " + text(name));
}

std::string presetJson(const std::string& name) { return presetText(name); }

Morphology loadMorphology(const std::string& preset_or_path) {
  if (findPreset(preset_or_path)) return preset(preset_or_path);
  std::error_code ec;
  if (!std::filesystem::exists(preset_or_path, ec))
    throw MorphologyError(preset_or_path, {{"", "<neither a preset nor an existing file>",
                                            "a preset name (" + joinQuoted(presetNames()) +
                                                ") or a morphology JSON file"}});
  return loadMorphologyFile(preset_or_path);
}

}  // namespace walker::model
