// The project's physical and mathematical constants, one definition each, for every layer
// (the pure core, the models, the verification and the command line).
#pragma once

namespace walker {

inline constexpr double kPi = 3.14159265358979323846;
/// Gravity's magnitude [m/s^2], along -z: the value every model, sensor and check uses.
inline constexpr double kGravity = 9.81;

}  // namespace walker
