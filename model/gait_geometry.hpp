// The crawl gait's view of a robot (controller/gait.hpp's GaitGeometry), built from a
// morphology: the gait itself reads no model types.
#pragma once

#include <walker/controller/gait.hpp>
#include <walker/model/morphology.hpp>

namespace walker::model {

/// The leg geometry of `m` for the crawl gait: one GaitLeg per leg (foot), in the
/// morphology's order, with the mount frames in the body frame (the walker's middle
/// segment, a robot's floating base) at the standing posture (every joint that is not a
/// leg joint at its posture value) and the posture of every joint.
///
/// A general robot's legs are the three joints nearest each foot (hip yaw, hip pitch,
/// knee), which must have the walker's shape: the hip pitch joint on the x axis of the hip
/// yaw's joint frame, the knee on the hip pitch's, the foot centre on the knee's, with no
/// turn between these frames at zero angles (the mount frame is the hip yaw's joint frame),
/// no prismatic joint among them, and every foot of the same radius.  The crawl's own
/// checks (the joint axes, four legs or more, reach) stay in CrawlGait.
///
/// Throws MorphologyError if `m` is invalid, std::invalid_argument (naming the foot and
/// what is missing) for a robot without such legs.
control::GaitGeometry gaitGeometry(const Morphology& m);

}  // namespace walker::model
