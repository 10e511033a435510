// URDF export of a morphology, so that other tools load the same robot.
//
// The middle trunk segment is the root link ("trunk_middle"); the rear and front
// segments ("trunk_rear", "trunk_front") hang off it through the trunk joints; each leg
// has links "<leg>_coxa", "<leg>_femur", "<leg>_tibia" connected by revolute joints
// named as in the morphology.  Inertials carry each body's mass, centre of mass and
// inertia about the centre of mass; joints carry origin, axis, position limits, effort
// (torque) and velocity limits; each tibia carries the foot sphere as collision and
// visual geometry, links carry boxes / cylinders as visuals.  The floating base is
// implicit (URDF has no free joint): a consumer adds it.
#pragma once

#include <string>

#include "model/morphology.hpp"

namespace walker::model {

/// URDF XML text for the morphology (robot name = morphology name).
std::string toUrdf(const Morphology& m);

/// Writes toUrdf(m) to `path` atomically (io::AtomicFile: a temporary file beside it,
/// renamed into place once complete).  Throws io::WriteError naming the file.
void writeUrdf(const Morphology& m, const std::string& path);

}  // namespace walker::model
