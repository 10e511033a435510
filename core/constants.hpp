// The project's physical and mathematical constants, one definition each, for every layer
// (the pure core, the models, the verification and the command line).
#pragma once

#include <cmath>
#include <limits>
#include <optional>

namespace walker {

inline constexpr double kPi = 3.14159265358979323846;
/// Gravity's magnitude [m/s^2], along -z: the value every model, sensor and check uses.
inline constexpr double kGravity = 9.81;
/// A quantity not measured (a NaN in a record or a CSV cell).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The joints' mechanical stops (Hunt-Crossley: beyond a limit by x, moving further in at ẋ,
/// the torque k x (1 + d ẋ), never pulling), where a model leaves them unset: k per N m of
/// the joint's torque limit, so that the actuator's whole torque presses 0.01 rad into the
/// stop; k for a joint without a torque limit; d.
inline constexpr double kStopStiffnessPerTorque = 100;    ///< [1/rad]
inline constexpr double kStopStiffnessUnlimited = 1e3;    ///< [N m/rad]
inline constexpr double kStopDissipation = 1.0;           ///< [s/rad]
/// A stop's stiffness: `set` when given, else the default for `torque_limit`.
inline double stopStiffness(std::optional<double> set, double torque_limit) {
  if (set) return *set;
  return torque_limit > 0 && std::isfinite(torque_limit) ? kStopStiffnessPerTorque * torque_limit
                                                  : kStopStiffnessUnlimited;
}

}  // namespace walker
