// URDF export of a model file (a walker morphology or a general robot), so that other tools
// load the same robot.
//
// One link per body of the model's Robot description (model/robot.hpp), one joint per
// joint (revolute, continuous or prismatic, named as in the model), inertials with each
// body's mass, centre of mass and inertia about the centre of mass, joints with origin,
// axis, position limits (not for continuous joints), effort (torque) and velocity limits;
// each foot is a sphere, written as collision and visual geometry of its link at the
// sphere's centre (walker model import-urdf reads it back as the foot).  A link's frame is
// its joint's frame, as URDF requires: for the walker, the rear and front trunk links
// have their origins at the trunk joints (parent_point in the middle segment), so their
// inertials, boxes and leg mounts are shifted by -child_point from the morphology's
// segment frames.
//
// The walker: the middle trunk segment is the root link ("trunk_middle"); the rear and
// front segments ("trunk_rear", "trunk_front") hang off it through the trunk joints; each
// leg has links "<leg>_coxa", "<leg>_femur", "<leg>_tibia"; segments carry boxes and links
// cylinders as visuals.  The floating base is implicit (URDF has no free joint): a
// consumer adds it.
#pragma once

#include <string>

#include <walker/model/morphology.hpp>

namespace walker::model {

/// URDF XML text for the model (robot name = the model's name).
std::string toUrdf(const Morphology& m);

/// Writes toUrdf(m) to `path` atomically (io::AtomicFile: a temporary file beside it,
/// renamed into place once complete).  Throws io::WriteError naming the file.
void writeUrdf(const Morphology& m, const std::string& path);

}  // namespace walker::model
