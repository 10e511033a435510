// libFuzzer harness of the morphology loader (model::parseMorphology).  Any input may be
// refused with a MorphologyError; nothing else may escape (an uncaught exception aborts),
// and an accepted morphology must pass validateMorphology and survive its own JSON round
// trip unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <walker/model/morphology.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace m = walker::model;
  const std::string text(reinterpret_cast<const char*>(data), size);
  m::Morphology morph;
  try {
    morph = m::parseMorphology(text, "fuzz");
  } catch (const m::MorphologyError&) {
    return 0;
  }
  if (!m::validateMorphology(morph).empty()) std::abort();
  const std::string json = m::toJson(morph);
  if (m::toJson(m::parseMorphology(json, "round trip")) != json) std::abort();
  return 0;
}
