// What a physically plausible run of the robot keeps to (check 13's limits): facts of the
// robot that the simulation stage reads from it (sim::plausibilityLimits,
// verification/simulation/recorder.hpp) and the bounds the check judges a run by
// (verification/checks/checks.hpp).  Plain data, no Simbody.
#pragma once

#include <string>
#include <vector>

namespace walker::verify {

/// What a physically plausible run of the robot keeps to (docs/theory.md section 5.2, check
/// 13): filled from the robot (sim::plausibilityLimits); `known` false means the caller gave
/// none, and the check then says it did not run.
struct PlausibilityLimits {
  bool known = false;
  double ground_height = 0;                 ///< [m]
  double standing_height = 0;               ///< the base origin's height over the ground standing [m]
  std::vector<std::string> bodies;          ///< the base, then the body each joint moves
  std::vector<std::string> joints, feet;
  std::vector<double> lower, upper;         ///< joint limits, joint order [rad or m]
  std::vector<double> foot_radius;          ///< [m]
  double limit_tolerance = 0.05;            ///< beyond a joint limit [rad or m]
  double low_fraction = 0.5;                ///< the base below this fraction of its standing height...
  double low_time = 0.1;                    ///< ...for longer than this has collapsed [s]
  /// a foot sliding this far within one stance phase [m] (sim::plausibilityLimits: half the
  /// base's standing height)
  double slide = 0.02;
  /// a body that carries no foot pressed on the ground by more than this fraction of the
  /// robot's weight has fallen on it (whole-body contact: the trunk, a thigh)
  double body_touch = 0.05;
};

}  // namespace walker::verify
