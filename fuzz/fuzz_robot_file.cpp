// libFuzzer harness of the robot model loader (model::parseMorphology on files of kind
// "robot").  Any input may be refused with a MorphologyError; nothing else may escape.  An
// accepted model must pass validateMorphology and survive its JSON round trip unchanged,
// and a robot's names must be safe names, its size within limits::kMaxBodies, and each foot
// must carry the whole weight within the penetration rule, checked here again from Hertz's
// law (d = (3 m g / (4 E* sqrt(R)))^(2/3) < limits::kMaxFootPenetration R).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <walker/core/json_reader.hpp>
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
  if (!morph.isRobot()) return 0;
  const m::Robot& r = morph.robot();
  if (r.bodies.size() > static_cast<std::size_t>(m::limits::kMaxBodies)) std::abort();
  auto safe = [](const std::string& s) { return walker::isSafeName(s); };
  if (!safe(morph.name)) std::abort();
  for (std::size_t i = 0; i < r.bodies.size(); ++i)
    if (!safe(r.bodies[i].name) || (i > 0 && !safe(r.bodies[i].joint.spec.name))) std::abort();
  const double weight = morph.totalMass() * 9.81;
  for (const m::RobotFoot& f : r.feet) {
    if (!safe(f.name)) std::abort();
    const double d =
        std::pow(3 * weight / (4 * morph.contact.stiffness * std::sqrt(f.radius)), 2.0 / 3.0);
    if (!(d < m::limits::kMaxFootPenetration * f.radius)) std::abort();
  }
  return 0;
}
