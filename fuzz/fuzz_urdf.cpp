// libFuzzer harness of the URDF importer (model::importUrdf), with one foot, the link named
// "foot" (a sphere of 0.02 m unless it has a <collision> sphere), and the presets' contact.
// Any input may be refused with a MorphologyError; nothing else may escape (an uncaught
// exception aborts).  An accepted model must pass validateMorphology, have safe names, at
// most limits::kMaxJoints joints, and survive its JSON round trip unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <walker/core/json_reader.hpp>
#include <walker/model/morphology.hpp>
#include <walker/model/urdf_import.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace m = walker::model;
  static const m::Contact contact = m::preset("arachnid").contact;
  const std::string text(reinterpret_cast<const char*>(data), size);
  m::UrdfImportOptions options;
  options.feet = {"foot"};
  options.foot_radius = 0.02;
  options.contact = contact;
  m::Morphology model;
  try {
    model = m::importUrdf(text, options, "fuzz").model;
  } catch (const m::MorphologyError&) {
    return 0;
  }
  if (!m::validateMorphology(model).empty()) std::abort();
  if (!walker::isSafeName(model.name) || model.jointCount() > m::limits::kMaxJoints)
    std::abort();
  for (const std::string& name : model.jointNames())
    if (!walker::isSafeName(name)) std::abort();
  const std::string json = m::toJson(model);
  if (m::toJson(m::parseMorphology(json, "round trip")) != json) std::abort();
  return 0;
}
