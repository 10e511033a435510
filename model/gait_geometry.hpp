// The crawl gait's view of a robot (controller/gait.hpp's GaitGeometry), built from a
// morphology: the gait itself reads no model types.
#pragma once

#include "controller/gait.hpp"
#include "model/morphology.hpp"

namespace walker::model {

/// The leg geometry of `m` for the crawl gait: one GaitLeg per leg (foot), in the
/// morphology's order, with the mount frames in the body (middle segment) frame at the
/// standing posture (the trunk joints at their posture angles) and the posture of every
/// joint.  Throws MorphologyError if `m` is invalid.
control::GaitGeometry gaitGeometry(const Morphology& m);

}  // namespace walker::model
