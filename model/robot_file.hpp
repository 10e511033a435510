// Internal to model/: the "robot" kind of model file (layout in robot_file.cpp), read,
// checked and written for the morphology's loader and writer (model/morphology_read.cpp,
// morphology_write.cpp).
#pragma once

#include <vector>

#include <walker/core/json_reader.hpp>
#include <walker/model/morphology.hpp>

namespace walker::model::detail {

/// Reads the robot keys of `root` (everything but schema_version, kind, name and
/// description) into m, making m.body a Robot.  Problems go to root's log.
void readRobot(json::ObjectReader& root, Morphology& m);
/// The semantic rules of a robot file on m (a robot: m.isRobot()); `log` (may be null) holds the
/// paths that reading tainted.
std::vector<JsonIssue> validateRobot(const Morphology& m, const json::ReadLog* log);
/// Writes the robot keys of m (a robot) into j.
void writeRobot(json::Json& j, const Morphology& m);

}  // namespace walker::model::detail
