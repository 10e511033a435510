// Morphology: writing JSON (toJson), the layout morphology_read.cpp reads.
#include <walker/model/morphology.hpp>

#include <walker/model/json_model.hpp>
#include <walker/model/morphology_internal.hpp>
#include <walker/model/robot_file.hpp>

#include <nlohmann/json.hpp>

namespace walker::model {

namespace {

using json::Json;
using namespace detail;

void writeJointSpec(Json& j, const JointSpec& js) {
  j["axis"] = toJsonValue(js.axis);
  j["limits"] = Json::array({js.lower, js.upper});
  writeActuator(j, js);
}

}  // namespace

std::string toJson(const Morphology& m) {
  Json j = Json::object();
  j["schema_version"] = m.schema_version;
  if (m.isRobot()) j["kind"] = "robot";
  j["name"] = m.name;
  j["description"] = m.description;
  if (m.isRobot()) {
    writeRobot(j, m);
    j["contact"] = contactJson(m.contact);
    j["ground"] = {{"height", m.ground.height}};
    return j.dump(2) + "\n";
  }

  Json segments = Json::object();
  for (const TrunkSegment& seg : m.walker().segments) {
    Json s = Json::object();
    s["size"] = toJsonValue(seg.size);
    writeBody(s, seg.body);
    segments[seg.name] = s;
  }
  Json joints = Json::array();
  for (const TrunkJoint& tj : m.walker().trunk_joints) {
    Json t = Json::object();
    t["name"] = tj.joint.name;
    t["child"] = tj.child;
    t["parent_point"] = toJsonValue(tj.parent_point);
    t["child_point"] = toJsonValue(tj.child_point);
    writeJointSpec(t, tj.joint);
    joints.push_back(t);
  }
  j["trunk"] = {{"segments", segments}, {"joints", joints}};

  Json legs = Json::array();
  for (const Leg& leg : m.walker().legs) {
    Json l = Json::object();
    l["name"] = leg.name;
    l["segment"] = leg.segment;
    l["mount"] = {{"position", toJsonValue(leg.mount_position)}, {"yaw", leg.mount_yaw}};
    for (std::size_t k = 0; k < 3; ++k) writeJointSpec(l[kLegJointKeys[k]], leg.joints[k]);
    for (std::size_t k = 0; k < 3; ++k) {
      Json& link = l[kLinkKeys[k]];
      link["length"] = leg.links[k].length;
      link["radius"] = leg.links[k].radius;
      writeBody(link, leg.links[k].body);
    }
    legs.push_back(l);
  }
  j["legs"] = legs;
  j["foot"] = {{"radius", m.walker().foot_radius}};

  j["posture"] = postureJson(m.jointNames(), m.posture);
  j["contact"] = contactJson(m.contact);
  j["ground"] = {{"height", m.ground.height}};
  return j.dump(2) + "\n";
}

}  // namespace walker::model
