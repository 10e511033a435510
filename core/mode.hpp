// How a law's torque reaches the joints (docs/theory.md section 5): at every integrator stage
// (continuous) or at the sample instants, held in between (sampled).  The host runs it; the
// checks, trial rows and reports read it, without Simbody.
#pragma once

#include <string>

#include <walker/core/enum_names.hpp>

namespace walker::host {

enum class Mode { continuous, sampled };
constexpr EnumNames<Mode, 2> enumNames(Mode) {
  return {"mode", {{{Mode::continuous, "continuous"}, {Mode::sampled, "sampled"}}}};
}
inline const char* toString(Mode m) { return enumToString(m); }
/// "continuous" or "sampled"; std::invalid_argument naming the value otherwise.
inline Mode parseMode(const std::string& s) { return enumParse<Mode>(s); }

}  // namespace walker::host
