// A run-time reconfiguration of the walker, as `walker simulate --reconfigure FROM:TO@Ts`
// gives it: the robot is built as morphology FROM; from time T its reference blends into
// TO's (verification/simulation/run_reference.hpp).  TO must be the same robot: the same joints.
#pragma once

#include <string>

#include <walker/model/morphology.hpp>

namespace walker::model {

struct Reconfiguration {
  std::string from, to;  ///< morphologies: preset names or model files
  double t0 = 0;         ///< when the blend starts [s], >= 0
};

/// Parses FROM:TO@T or FROM:TO@Ts (e.g. "mammal:arachnid@5s"); throws std::invalid_argument
/// "--reconfigure '<s>': expected FROM:TO@Ts, e.g. mammal:arachnid@5s" otherwise.
Reconfiguration parseReconfiguration(const std::string& s);

/// Throws std::invalid_argument unless `to` (r.to loaded) has the joints of `from` (r.from
/// loaded), by name and in order: "--reconfigure: TO and FROM are not the same robot
/// (their joints differ)".
void requireSameRobot(const Reconfiguration& r, const Morphology& from, const Morphology& to);

}  // namespace walker::model
