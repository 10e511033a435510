// Morphology's own functions and MorphologyError (the other jobs: morphology_internal.hpp).
#include <walker/model/morphology.hpp>

#include <walker/core/json_reader.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace walker::model {

namespace {

std::string errorMessage(const std::string& source, const std::vector<MorphologyIssue>& issues) {
  return source + ": " + json::describeIssues(issues, "");
}

}  // namespace

int Morphology::jointCount() const {
  return isRobot() ? robot().jointCount() : static_cast<int>(3 * walker().legs.size() + 2);
}

int Morphology::footCount() const {
  return static_cast<int>(isRobot() ? robot().feet.size() : walker().legs.size());
}

std::vector<const JointSpec*> Morphology::joints() const {
  std::vector<const JointSpec*> out;
  if (isRobot()) {
    for (int k = 0; k < robot().jointCount(); ++k) out.push_back(&robot().joint(k).spec);
    return out;
  }
  for (const Leg& leg : walker().legs)
    for (const JointSpec& j : leg.joints) out.push_back(&j);
  for (const TrunkJoint& tj : walker().trunk_joints) out.push_back(&tj.joint);
  return out;
}

std::vector<std::string> Morphology::jointNames() const {
  std::vector<std::string> names;
  for (const JointSpec* j : joints()) names.push_back(j->name);
  return names;
}

double Morphology::totalMass() const {
  if (isRobot()) return robot().totalMass();
  double mass = 0;
  for (const TrunkSegment& seg : walker().segments) mass += seg.body.mass;
  for (const Leg& leg : walker().legs)
    for (const Link& link : leg.links) mass += link.body.mass;
  return mass;
}

int Morphology::jointIndex(const std::string& name) const {
  const std::vector<std::string> names = jointNames();
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

MorphologyError::MorphologyError(std::string source, std::vector<MorphologyIssue> issues)
    : std::runtime_error(errorMessage(source, issues)),
      source_(std::move(source)),
      issues_(std::move(issues)) {}

}  // namespace walker::model
