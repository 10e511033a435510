// What the model and the law table say: `walker morphology show`, `walker model
// import-urdf` and `walker laws`, each printing to a stream (the command line,
// apps/cli_model.cpp, only fills the arguments).
#pragma once

#include <iosfwd>
#include <string>

#include <walker/model/morphology.hpp>
#include <walker/model/urdf_import.hpp>

namespace walker::apps {

/// walker morphology show: the bodies, joints, limits, feet and contact (as JSON with
/// `as_json`).
void printMorphology(const model::Morphology& m, bool as_json, std::ostream& out);

/// walker model import-urdf: the URDF as a model file, and how it stands.
struct ImportArgs {
  std::string urdf, out, feet, posture;  ///< feet: LINK,...; posture: JOINT=VALUE,...
  model::UrdfImportOptions options;
};
/// Writes the model file and prints the robot and its standing; 0, or throws
/// std::invalid_argument (bad --posture, an output that is an input) or the import's error.
int runImportUrdf(ImportArgs a, std::ostream& out);

/// walker laws: every law of the table (and any a plugin registered) with its equation,
/// kind, claim, torque and help.
void printLaws(std::ostream& out);

}  // namespace walker::apps
